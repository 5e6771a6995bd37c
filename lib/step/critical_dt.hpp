// The critical time step of the current model (docs/model.md section 4).
#pragma once
#include <string>

#include "step/world.hpp"

namespace breccia {

struct TimeStepCheck {
  double dt_critical = 0.0;  ///< s
  double ratio = 0.0;        ///< dt / dt_critical
  std::int32_t body = -1;    ///< the limiting body
  bool rotational = false;   ///< the rotational term is the larger
  bool unsafe = false;       ///< ratio > 1: the step is unstable, refuse
  bool warn = false;         ///< ratio > config.dt_safety
  std::string message;       ///< empty when neither
};

/// Each body is treated as held by its bonds and by two contacts, against a
/// neighbour of equal mass: omega^2 = 2 k / m + 2 (2 kn r^2 + sum over bonds of
/// kr + kb |a|^2) / I (translation and rotation summed: a spring at a lever arm
/// couples them); dt_crit = 2 / omega_max.
TimeStepCheck check_time_step(const World& w);

/// fraction x check_time_step(w).dt_critical, s: a time step derived from the
/// limiting body (in a bonded assembly, its smallest cell against its
/// stiffest bonds; docs/model.md section 4). Throws std::invalid_argument
/// when the world has nothing to limit it or the step falls outside dt's
/// range (step/config.hpp).
double derived_time_step(const World& w, double fraction);

}  // namespace breccia
