// The quasi-static criterion: how far the bodies are from equilibrium.
#pragma once

#include "step/world.hpp"

namespace breccia {

/// Mean |net force| over the bodies divided by the mean normal force of the
/// force-carrying contacts (between bodies and with walls): the usual
/// quasi-static criterion, from the forces of the last step (bodies.fx, fy,
/// saved in checkpoints). 1 when there is no contact or no body. Reads the
/// state only: compaction's convergence test and every row of curves.csv
/// use this one definition.
double unbalanced_ratio(const World& w);

}  // namespace breccia
