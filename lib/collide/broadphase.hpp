// Broad phase: candidate pairs whose bounding circles come within a skin, from a
// uniform grid. The list is kept until the two largest displacements since the
// rebuild sum to the skin, so it is rebuilt rarely; it is a superset of the overlapping pairs, so
// results never depend on when it was rebuilt (docs/determinism.md).
#pragma once
#include <cstdint>
#include <vector>

#include "state/bodies.hpp"

namespace breccia {

struct BroadPhase {
  std::vector<std::uint64_t> pairs;  ///< pair_key(i, j), i < j, strictly increasing
  std::vector<double> ref_x, ref_y;  ///< centroids at the last rebuild
  double skin = 0.0;                 ///< m, used at the last rebuild
  double max_disp = 0.0;             ///< m, the largest body displacement from ref_x/ref_y (update_broadphase)
  std::int64_t rebuilds = 0;
  bool valid = false;
};

/// Rebuilds `bp` if it is invalid, the body count changed, or the two largest
/// body displacements since the last rebuild sum to more than the skin
/// (so no pair left out can have closed the skin). Returns true when it rebuilt.
bool update_broadphase(BroadPhase& bp, const Bodies& b, double skin, int threads);

/// Unconditional rebuild.
void rebuild_broadphase(BroadPhase& bp, const Bodies& b, double skin, int threads);

}  // namespace breccia
