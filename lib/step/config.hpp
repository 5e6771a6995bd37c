// Settings of the time step (docs/model.md section 4): the physics, saved in
// checkpoints and hashed, and the run options, which say how to compute but
// never what (saved in checkpoints as run info, never hashed). Each has one
// validator, used by every entry (scenario, C API, checkpoint, protocol).
#pragma once
#include <cstdint>
#include <string>

#include "collide/narrowphase.hpp"
#include "geom/vec2.hpp"

namespace breccia {

/// The one range of the time step, s: below 1e-12 s nothing moves in any
/// run's length; above 1 s no granular simulation is stable.
inline constexpr double kDtMin = 1.0e-12, kDtMax = 1.0;

struct PhysicsConfig {
  double dt = 1.0e-4;       ///< time step, s: the one default (the paper's series set their own)
  double damp_t = 0.0;      ///< translational mass-proportional damping c_t, 1/s
  double damp_r = 0.0;      ///< rotational damping c_r, 1/s
  Vec2 gravity{0.0, 0.0};   ///< m/s^2
  double skin = 0.0;        ///< broad-phase skin, m (0: 0.2 x mean bounding radius)
  double dt_safety = 0.5;   ///< dt above this fraction of the critical step warns
  ContactLaw law = ContactLaw::area_depth;
};

/// Not physics: how to compute, never what (the bits do not depend on these).
struct RunOptions {
  int threads = 1;          ///< OpenMP threads, 1..1024
  SimdLevel simd = SimdLevel::automatic;
  /// Reuse each pair's narrow-phase classification while it provably holds
  /// (NarrowCache); false classifies every pair every step. Not saved.
  bool reuse_classification = true;
};

struct StepConfig : PhysicsConfig, RunOptions {};

/// "" if dt is in [kDtMin, kDtMax] s, else "dt = <value> s is outside ..." .
std::string dt_error(double dt);
/// "" if every physics field is valid, else the first that is not, with its
/// value and range ("dt = ...", "damp_t = ...").
std::string physics_error(const PhysicsConfig& c);
/// "" if the run options are valid, else which is not ("threads = ...").
std::string run_options_error(const RunOptions& r);

}  // namespace breccia
