// The recorded step: the boundary stage (the flexible boundary's perimeter,
// ramp and loads, from World::boundary) and then step_world. Every driver
// steps through it (the protocol, the C API, replay), so a run record of a
// flexible test replays with the same floating-point operations.
#pragma once
#include <cstdint>

#include "step/world.hpp"

namespace breccia {

/// Writes the flexible boundary's loads for the coming step (nothing when
/// w.boundary is inactive).
void boundary_stage(World& w);

/// The weight of the perimeter found at the last re-detection in the loads
/// of `step`, (k + 1) / redetect_every with k the steps since it (1 when
/// there is no earlier perimeter to fade out).
double perimeter_blend(const BoundaryLoads& b, std::int64_t step);

/// boundary_stage, then step_world; n times.
void advance(World& w, std::int64_t n = 1);

}  // namespace breccia
