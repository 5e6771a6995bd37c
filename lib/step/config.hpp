// Settings of the time step (docs/model.md section 4). Part of the state: a
// checkpoint restores them.
#pragma once
#include <cstdint>

#include "collide/narrowphase.hpp"
#include "geom/vec2.hpp"

namespace breccia {

struct StepConfig {
  double dt = 1.0e-4;       ///< time step, s
  double damp_t = 0.0;      ///< translational mass-proportional damping c_t, 1/s
  double damp_r = 0.0;      ///< rotational damping c_r, 1/s
  Vec2 gravity{0.0, 0.0};   ///< m/s^2
  double skin = 0.0;        ///< broad-phase skin, m (0: 0.2 x mean bounding radius)
  double dt_safety = 0.5;   ///< dt above this fraction of the critical step warns
  ContactLaw law = ContactLaw::area_depth;
  // Not physics: how to compute, never what (the bits do not depend on these).
  int threads = 1;
  SimdLevel simd = SimdLevel::automatic;
  /// Reuse each pair's narrow-phase classification while it provably holds
  /// (NarrowCache); false classifies every pair every step. Not saved.
  bool reuse_classification = true;
};

}  // namespace breccia
