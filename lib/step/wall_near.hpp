// Which (wall, body) slots can touch this step: a list kept between steps, so
// that the wall stage does not measure every body against every wall each step
// (on the 1500-body biaxial box that pass was ~4 % of the step).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "geom/vec2.hpp"
#include "state/walls.hpp"

namespace breccia {

struct Bodies;

/// The slots q n + i (wall q, body i) whose bounding circle came within
/// `reach` of the wall when the list was built, ascending. It holds every slot
/// that can touch while the bodies have moved, since the build, less than
/// 3/4 reach together with the walls' travel along their normals (and no wall
/// turned): a body then approaches a wall by less than 3/4 reach, and the
/// quarter left is room, far beyond rounding, for how the distances were
/// computed. The step lists with reach = 4 skins: a body moves less than a
/// skin from the broad phase's reference, so the list lasts until a wall has
/// travelled about a skin or the broad phase is rebuilt.
struct WallNear {
  std::vector<std::int64_t> slots;
  std::vector<double> offset;  ///< each wall's offset at the build, m
  std::vector<Vec2> normal;    ///< each wall's normal at the build
  double reach = -1.0;         ///< m (< 0: no list)
  double disp = 0.0;           ///< the bodies' largest displacement from the broad phase's reference at the build, m
  std::int64_t bodies = -1;
  std::int64_t builds = 0;     ///< (for the benchmarks)
};

/// The slots that may touch this step (a superset of those whose bounding
/// circle reaches past its wall, ascending), rebuilding the list when it no
/// longer holds. disp: the largest displacement of any body from the broad
/// phase's reference, m (BroadPhase::max_disp); rebuilt: whether that
/// reference was taken this step; reach: the distance to list, m (> 0).
std::span<const std::int64_t> near_wall_slots(WallNear& wn, const Bodies& b, const std::vector<Wall>& walls,
                                              double disp, bool rebuilt, double reach);

}  // namespace breccia
