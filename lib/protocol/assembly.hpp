// Generation stage: N angular base particles placed without overlap in a
// circle (or a box), split into bonded sub-particles for series B
// (docs/model.md sections 1 and 5).
#pragma once
#include "protocol/spec.hpp"
#include "step/world.hpp"

namespace breccia {

/// Builds the world of a test: materials, particles, the bond strength law
/// when it is on, the time step when spec.dt_critical_fraction derives it,
/// and walls when the boundary is BoundaryKind::walls. Throws
/// std::invalid_argument naming the bad parameter.
World build_assembly(const BiaxialSpec& spec);

/// The smallest dt_critical_fraction (0 means none: dt as given).
inline constexpr double kDtCriticalFractionMin = 1e-3;

/// The spec with step.dt as build_assembly sets it: unchanged unless
/// dt_critical_fraction > 0, then builds the assembly to derive it (so that
/// a campaign plans its steps and output intervals with the dt it runs).
BiaxialSpec with_derived_time_step(BiaxialSpec spec);

/// A wall's settings from the boundary spec: friction, servo gain, integral
/// action and speed limit (the box's walls and the flexible test's platens).
void apply_wall_settings(Wall& q, const BoundarySpec& b);

/// Throws std::invalid_argument for a parameter out of its range.
void validate_spec(const BiaxialSpec& spec);

}  // namespace breccia
