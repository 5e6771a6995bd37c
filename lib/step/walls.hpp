// Wall kinematics and the stress servo (docs/model.md section 5): part of the
// step so that any driver (CLI, C API, protocol) moves walls identically.
#pragma once
#include "step/world.hpp"

namespace breccia {

/// Wall length for its stress, m.
double wall_length(const World& w, std::size_t wall);

/// After the forces of a step: stresses from the reactions, servo velocities,
/// then offsets advanced by velocity * dt.
void update_walls(World& w);

}  // namespace breccia
