#include "boundary/advance.hpp"

#include <algorithm>
#include <vector>

#include "boundary/flexible.hpp"

namespace breccia {

void boundary_stage(World& w) {
  BoundaryLoads& b = w.boundary;
  if (!b.active) return;
  const std::int64_t k = w.step - b.stage_start;
  if (k % b.redetect_every == 0) {
    // The perimeter it replaces fades out over the coming interval; an
    // unchanged perimeter keeps its loads exactly (no blend at all).
    std::vector<std::int32_t> old = std::move(b.flex.body);
    detect_perimeter(b.flex, w);
    b.flex.prev_body.clear();
    if (old != b.flex.body) b.flex.prev_body = std::move(old);
  }
  // Ramp the confining stress: a loose assembly under the full stress would
  // drive its perimeter grains into the gaps at tens of m/s.
  // With platens (walls 0 and 1) the flexible boundary carries the lateral
  // stress only, and the platens' stress servo ramps with it.
  const bool platens = w.walls.size() >= 2;
  if (b.ramp_steps > 0.0) {
    const double s = b.target * std::min(1.0, static_cast<double>(k + 1) / b.ramp_steps);
    b.flex.sxx = s;
    b.flex.syy = platens ? 0.0 : s;
    if (platens) w.walls[0].target_stress = w.walls[1].target_stress = s;
  }
  apply_boundary_loads(b.flex, w, perimeter_blend(b, w.step));
  // A platen's stress, force / length, is the sample's mean axial stress when
  // length = (boundary polygon area) / (platen gap): in equilibrium the mean
  // stress is (1/A) sum f (x) x over the boundary forces, F H for the platens
  // and sxx A for the flexible loads. A fixed width would not do for a
  // barrel-shaped sample.
  if (platens) {
    const double gap = -w.walls[1].offset - w.walls[0].offset;
    if (b.flex.area > 0.0 && gap > 0.0) w.walls[0].length = w.walls[1].length = b.flex.area / gap;
  }
}

double perimeter_blend(const BoundaryLoads& b, std::int64_t step) {
  if (b.flex.prev_body.empty() || b.redetect_every <= 1 || step < b.stage_start) return 1.0;
  const std::int64_t k = (step - b.stage_start) % b.redetect_every;
  return static_cast<double>(k + 1) / static_cast<double>(b.redetect_every);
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
