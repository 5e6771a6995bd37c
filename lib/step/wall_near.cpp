#include "step/wall_near.hpp"

#include <cmath>

#include "state/bodies.hpp"

namespace breccia {
namespace {

bool still_holds(const WallNear& wn, const Bodies& b, const std::vector<Wall>& walls, double disp, bool rebuilt) {
  if (wn.reach < 0.0 || rebuilt || wn.bodies != static_cast<std::int64_t>(b.size()) ||
      wn.offset.size() != walls.size())
    return false;
  // A body has moved at most disp + wn.disp since the build (both measured
  // from the broad phase's reference, which has not changed).
  double travel = 0.0;
  for (std::size_t q = 0; q < walls.size(); ++q) {
    if (walls[q].normal.x != wn.normal[q].x || walls[q].normal.y != wn.normal[q].y) return false;
    travel = std::fmax(travel, std::fabs(walls[q].offset - wn.offset[q]));
  }
  return disp + wn.disp + travel < 0.75 * wn.reach;
}

void build(WallNear& wn, const Bodies& b, const std::vector<Wall>& walls, double disp, double reach) {
  const auto n = static_cast<std::int64_t>(b.size());
  const double *x = b.x.data(), *y = b.y.data(), *rad = b.radius.data();
  wn.slots.clear();
  wn.offset.clear();
  wn.normal.clear();
  for (std::size_t q = 0; q < walls.size(); ++q) {
    const Wall& wl = walls[q];
    for (std::int64_t i = 0; i < n; ++i)
      if (!(wall_gap(wl, x[i], y[i]) >= rad[i] + reach)) wn.slots.push_back(static_cast<std::int64_t>(q) * n + i);
    wn.offset.push_back(wl.offset);
    wn.normal.push_back(wl.normal);
  }
  wn.reach = reach;
  wn.disp = disp;
  wn.bodies = n;
  ++wn.builds;
}

}  // namespace

std::span<const std::int64_t> near_wall_slots(WallNear& wn, const Bodies& b, const std::vector<Wall>& walls,
                                              double disp, bool rebuilt, double reach) {
  if (!still_holds(wn, b, walls, disp, rebuilt)) build(wn, b, walls, disp, reach);
  return wn.slots;
}

}  // namespace breccia
