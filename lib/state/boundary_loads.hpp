// The flexible stress boundary's state (lib/boundary/flexible.hpp has its
// functions), held by the World so that its loads are a stage of the recorded
// step (lib/boundary/advance.hpp) and a run record can replay them.
#pragma once
#include <cstdint>
#include <vector>

#include "geom/vec2.hpp"

namespace breccia {

struct FlexibleBoundary {
  // Persistent (checkpointed) state.
  int sectors = 0;                  ///< angular sectors used to find the perimeter
  std::vector<std::int32_t> vertex; ///< the outermost vertex (global id) that selected each body
  std::vector<std::int32_t> body;   ///< perimeter bodies, counter-clockwise by centroid angle
  /// The perimeter before the last re-detection when it differed (else
  /// empty): its loads fade out over the re-detection interval while those
  /// of `body` fade in, so that no load jumps when the perimeter changes.
  std::vector<std::int32_t> prev_body;
  double sxx = 0.0, syy = 0.0;      ///< target boundary stress, Pa, compression +
  // Geometry of the boundary polygon at the last apply (derived, m, m^2).
  double area = 0.0;
  /// Effective extent 4 sqrt(I/A) from the second moments about the centroid
  /// (the axes of an ellipse of the same moments), m.
  double width = 0.0, height = 0.0;
  Vec2 centroid;
  double sxx_applied = 0.0, syy_applied = 0.0;  ///< boundary stress from the applied forces, Pa
};

/// The boundary stage's schedule: before step s it re-detects the perimeter
/// when k = (s - stage_start) % redetect_every == 0 (keeping the perimeter it
/// replaces as prev_body when they differ), blends the two perimeters' loads
/// with weight (k + 1) / redetect_every on the new one, ramps sxx = syy = target *
/// min(1, (s - stage_start + 1) / ramp_steps) when ramp_steps > 0 (with
/// platens, walls 0 and 1, syy = 0 and the ramp is their target stress), and
/// writes the loads; with platens it then sets their length (advance.cpp). Not in the state hash (the loads it writes, bodies.ex/ey, are);
/// saved with the protocol blob and journalled as the "boundary" call.
struct BoundaryLoads {
  bool active = false;
  FlexibleBoundary flex;
  std::int64_t stage_start = 0;     ///< step
  std::int64_t redetect_every = 1;  ///< steps, >= 1
  double target = 0.0;              ///< Pa, compression +
  double ramp_steps = 0.0;          ///< 0: no ramp
};

}  // namespace breccia
