#include "app/progress.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

namespace breccia {

StepEstimate estimate_steps(std::span<const TestProgress> tests) {
  double past_sum = 0.0;
  int past_n = 0;
  for (const auto& t : tests)
    if (t.stage >= 1) {
      past_sum += static_cast<double>(t.compaction_done);
      ++past_n;
    }
  auto expected_compaction = [&](const TestProgress& t) {
    if (past_n > 0) return std::max(past_sum / past_n, static_cast<double>(t.compaction_done));
    const double half_way = 2.0 * static_cast<double>(t.compaction_done);
    return std::clamp(half_way, static_cast<double>(t.compaction_min), static_cast<double>(t.compaction_max));
  };
  // A test not started yet is like the mean compacting one.
  double unknown_sum = 0.0;
  int unknown_n = 0;
  for (const auto& t : tests)
    if (t.stage == 0) {
      unknown_sum += expected_compaction(t);
      ++unknown_n;
    }
  StepEstimate e;
  for (const auto& t : tests) {
    const double shear = static_cast<double>(t.shear_steps), w = t.step_cost;
    if (t.stage >= 2) {
      e.done += w * (static_cast<double>(t.compaction_done) + shear);
    } else if (t.stage == 1) {
      e.done += w * (static_cast<double>(t.compaction_done) + t.shear_fraction * shear);
      e.left += w * (1.0 - t.shear_fraction) * shear;
    } else if (t.stage == 0) {
      e.done += w * static_cast<double>(t.compaction_done);
      e.left += w * (expected_compaction(t) - static_cast<double>(t.compaction_done) + shear);
    } else {
      const double c = past_n > 0     ? past_sum / past_n
                     : unknown_n > 0 ? unknown_sum / unknown_n
                                     : static_cast<double>(std::max(t.compaction_min, std::int64_t{1}));
      e.left += w * (c + shear);
    }
  }
  return e;
}

std::string time_left_text(double elapsed_s, const StepEstimate& e) {
  // Seconds to a tenth below 10 s, whole seconds above.
  auto sec = [](double t) {
    char b[32];
    std::snprintf(b, sizeof b, t < 10.0 ? "%.1f s" : "%.0f s", t);
    return std::string(b);
  };
  if (e.done <= 0.0 || elapsed_s <= 0.0) return sec(elapsed_s) + ", ~? s left";
  return sec(elapsed_s) + ", ~" + sec(e.left * elapsed_s / e.done) + " left";
}

}  // namespace breccia
