#include "boundary/advance.hpp"

#include <algorithm>

#include "boundary/flexible.hpp"

namespace breccia {

void boundary_stage(World& w) {
  BoundaryLoads& b = w.boundary;
  if (!b.active) return;
  const std::int64_t k = w.step - b.stage_start;
  if (k % b.redetect_every == 0) detect_perimeter(b.flex, w);
  // Ramp the confining stress: a loose assembly under the full stress would
  // drive its perimeter grains into the gaps at tens of m/s.
  if (b.ramp_steps > 0.0) b.flex.sxx = b.flex.syy = b.target * std::min(1.0, static_cast<double>(k + 1) / b.ramp_steps);
  apply_boundary_loads(b.flex, w);
}

void advance(World& w, std::int64_t n) {
  if (!w.boundary.active) {
    step_world(w, n);  // one call: the same batching as before for plain worlds
    return;
  }
  for (std::int64_t k = 0; k < n; ++k) {
    boundary_stage(w);
    step_world(w);
  }
}

}  // namespace breccia
