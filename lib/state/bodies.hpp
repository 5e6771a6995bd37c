// Structure-of-arrays storage of rigid sub-particles (docs/architecture.md).
// Every per-body quantity is its own array, indexed by body id 0..n-1.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "geom/vec2.hpp"
#include "state/fields.hpp"

namespace breccia {

// The per-body fields, one line each (state/fields.hpp), in checkpoint order.
#define BRECCIA_BODIES_FIELDS(X)                                                         \
  /* Kinematic state. */                                                                 \
  X(double, x, 0, "centroid, m")                                                         \
  X(double, y, 1, "")                                                                    \
  X(double, qc, 2, "orientation as (cos, sin)")                                          \
  X(double, qs, 3, "")                                                                   \
  X(double, theta, 4, "accumulated angle (sum of w dt), rad")                            \
  X(double, vx, 5, "velocity at the last half step, m/s")                                \
  X(double, vy, 6, "")                                                                   \
  X(double, w, 7, "angular velocity at the last half step, rad/s")                       \
  /* Forces of the current step (gathered from contacts, bonds, boundary). */            \
  X(double, fx, 8, "N")                                                                  \
  X(double, fy, 9, "N")                                                                  \
  X(double, tq, 10, "N m")                                                               \
  /* External loads set by a boundary controller before each step. */                    \
  X(double, ex, 11, "N")                                                                 \
  X(double, ey, 12, "N")                                                                 \
  X(double, et, 13, "N m")                                                               \
  /* Constant properties. Stored, not derived on load: a fixed body has */              \
  /* inv_mass 0 with mass > 0. */                                                        \
  X(double, mass, 14, "kg")                                                              \
  X(double, inv_mass, 17, "1/kg (0 for a fixed body)")                                   \
  X(double, inertia, 15, "kg m^2")                                                       \
  X(double, inv_inertia, 18, "1/(kg m^2)")                                               \
  X(double, area, 16, "m^2")                                                             \
  X(double, radius, 19, "bounding radius about the centroid, m")                         \
  X(std::int32_t, material, 20, "index into World::materials")                           \
  X(std::int32_t, base, 21, "base particle id")                                          \
  X(std::int32_t, vbegin, 22, "range in the flat vertex arrays")                         \
  X(std::int32_t, vcount, 23, "")
// The per-vertex fields (one flat array over all bodies), after the per-body
// ones in the checkpoint and the hash.
#define BRECCIA_BODY_VERTEX_FIELDS(X) \
  X(Vec2, local, 24, "vertices relative to the centroid in the body frame, m")

struct Bodies {
  BRECCIA_BODIES_FIELDS(BRECCIA_DECLARE_FIELD)
  BRECCIA_BODY_VERTEX_FIELDS(BRECCIA_DECLARE_FIELD)
  // Vertices in the world frame, refreshed by the transform stage each step:
  // a cache, derived from local and the pose, neither saved nor hashed.
  std::vector<Vec2> world;

  std::size_t size() const { return x.size(); }
  std::size_t vertex_count() const { return local.size(); }
  /// Capacity down to size: the arrays grow by doubling while a world is
  /// built (up to 2x the memory); the step calls this once after each change.
  void shrink_to_fit() {
    BRECCIA_BODIES_FIELDS(BRECCIA_SHRINK_FIELD)
    BRECCIA_BODY_VERTEX_FIELDS(BRECCIA_SHRINK_FIELD)
    world.shrink_to_fit();
  }

  /// Adds a body whose local vertices (about the centroid, counter-clockwise)
  /// are given; returns its id. The caller has validated the polygon.
  std::int32_t add(std::span<const Vec2> local_vertices, double mass_kg, double inertia_kgm2,
                   double area_m2, std::int32_t material_id, std::int32_t base_id, Vec2 position,
                   double angle_rad);

  /// Refreshes world[] from local[] and the orientations.
  void transform_vertices(int threads);
};

}  // namespace breccia
