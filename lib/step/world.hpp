// The complete simulation state and the time step (docs/architecture.md).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "collide/broadphase.hpp"
#include "geom/rng.hpp"
#include "state/bodies.hpp"
#include "state/boundary_loads.hpp"
#include "state/bonds.hpp"
#include "state/contacts.hpp"
#include "state/material.hpp"
#include "state/walls.hpp"
#include "step/config.hpp"
#include "step/wall_near.hpp"

namespace breccia {

/// Per-step diagnostics (not state: recomputed by every step).
struct StepStats {
  std::int64_t candidate_pairs = 0;
  std::int64_t bonds_broken_this_step = 0;
  double max_depth = 0.0;   ///< m
  double mean_depth = 0.0;  ///< m, over touching contacts
  double max_depth_rel = 0.0;   ///< depth / equivalent diameter of the smaller body
  double mean_depth_rel = 0.0;
  bool rebuilt = false;
};

/// Work arrays of the step, kept between steps only to avoid reallocating.
/// Never part of the state or the hash.
struct StepScratch {
  NarrowOutput narrow;                               // one slot per candidate pair
  NarrowOutput wall_geom;                            // wall contacts: one slot per (wall, body)
  std::vector<std::int64_t> wall_slots;              // the slots near their wall, in slot order
  WallNear wall_near;                                // the slots that may touch, kept between steps
  double auto_skin = -1.0;                           // effective_skin() without config.skin (< 0: not yet)
  std::vector<std::int32_t> body_start, body_items;  // CSR: per-body contact refs
  std::vector<std::int32_t> bond_start, bond_items;  // CSR: per-body bond refs
  std::vector<double> bfx, bfy, bpx, bpy, bm;      // bond force on i, point, moment on i
  std::vector<double> cfx, cfy;                      // contact force on j (contact_forces), N
  std::vector<std::uint64_t> bonded_keys;            // sorted keys of intact bonds
  std::size_t bonds_seen = SIZE_MAX;                 // rebuild trigger
  std::int64_t broken_seen = -1;
  std::vector<std::uint64_t> live_pairs;             // candidates less bonded pairs
  std::uint64_t live_version = 0;                    // changes with live_pairs
  NarrowCache narrow_cache;                          // classifications kept between steps
  Contacts spare_contacts;                           // last step's list, its buffers reused
  WallContacts spare_wall_contacts;
  bool contacts_same = false;                        // the same pairs as last step: body_* still hold
  std::vector<std::size_t> merge_first;
  std::vector<std::uint8_t> merge_kept, bond_fail;
  std::vector<std::int32_t> wall_start, wall_items, fill;
};

struct World {
  StepConfig config;
  std::vector<Material> materials;
  std::vector<BondStrength> bond_strengths;
  Bodies bodies;
  Bonds bonds;
  Contacts contacts;
  WallContacts wall_contacts;
  std::vector<Wall> walls;
  std::vector<BreakEvent> breaks;
  Rng rng;
  std::int64_t step = 0;
  double time = 0.0;  ///< s
  /// The flexible boundary, applied by advance() (boundary/advance.hpp)
  /// before each step_world; inactive unless a protocol sets it.
  BoundaryLoads boundary;

  // Derived caches.
  BroadPhase broad;
  StepScratch scratch;
  StepStats stats;

  /// Skin actually used by the broad phase, m.
  double effective_skin() const;
};

/// Advances the world by one step of config.dt (the stages are listed in
/// step.cpp in the order they run).
void step_world(World& w);

/// Advances n steps.
void step_world(World& w, std::int64_t n);

/// Drops every derived cache (after loading or editing the state).
void invalidate_caches(World& w);

}  // namespace breccia
