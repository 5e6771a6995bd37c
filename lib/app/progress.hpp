// Progress of a campaign in steps, for its status line, its plain progress
// lines off a terminal and its log: the time left is the steps left over the
// steps per second so far, so it is right from the first line (a fraction of
// compaction's step cap, which compaction rarely reaches, is not).
#pragma once
#include <cstdint>
#include <span>
#include <string>

namespace breccia {

struct TestProgress {
  int stage = -1;                       ///< -1 not started, 0 compaction, 1 shear, 2 finished, 3 stopped
  std::int64_t compaction_done = 0;     ///< steps of compaction so far (all of them once past it)
  std::int64_t compaction_min = 0;      ///< compaction.min_steps
  std::int64_t compaction_max = 1;      ///< compaction.max_steps
  std::int64_t shear_steps = 0;         ///< steps shearing takes (0: no shearing)
  double shear_fraction = 0.0;          ///< of those, done
  double step_cost = 1.0;               ///< relative cost of one of its steps (its bodies)
};

struct StepEstimate {
  double done = 0.0, left = 0.0;  ///< steps times step_cost, over all tests
};

/// Compaction's length is not known before it converges: tests past it give
/// the mean; before any is, a compacting test is taken to be half way (and at
/// least at compaction.min_steps), so the first estimate errs by at most the
/// compaction steps still unknown, never by the whole of shearing. Each
/// test's steps count by its step_cost: a campaign runs its costly tests
/// first, and unweighted steps made its cheap ones look as slow.
StepEstimate estimate_steps(std::span<const TestProgress> tests);

/// "12 s, ~40 s left" (or "~? s left" while nothing has run).
std::string time_left_text(double elapsed_s, const StepEstimate& e);

}  // namespace breccia
