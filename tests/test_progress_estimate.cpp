// The campaign's time left, from steps (lib/app/progress.cpp): right from the
// first progress line, not only once compaction's step cap is approached.
#include <doctest/doctest.h>

#include <vector>

#include "app/progress.hpp"

using namespace breccia;

namespace {
TestProgress test_at(int stage, std::int64_t compaction_done, double shear_fraction = 0.0) {
  TestProgress t;
  t.stage = stage;
  t.compaction_done = compaction_done;
  t.compaction_min = 2000;
  t.compaction_max = 400000;  // the paper campaign's cap: compaction converges far below it
  t.shear_steps = 100000;
  t.shear_fraction = shear_fraction;
  return t;
}
}  // namespace

TEST_CASE("early in compaction the steps left include all of shearing") {
  // 1 % of the way through the first test's compaction by its cap: the old
  // estimate (a fraction of the cap) said ~0 s left here.
  const std::vector<TestProgress> one{test_at(0, 4000)};
  const StepEstimate e = estimate_steps(one);
  CHECK(e.done == 4000.0);
  // Half way through compaction (8000 in all), then the 100000 steps of shearing.
  CHECK(e.left == 4000.0 + 100000.0);
  // 10 s for 4000 steps: 104000 steps left is 260 s.
  CHECK(time_left_text(10.0, e) == "10 s, ~260 s left");
}

TEST_CASE("tests past compaction give its length; tests not started count in full") {
  const std::vector<TestProgress> ts{test_at(2, 6000), test_at(1, 10000, 0.25), test_at(0, 1000), test_at(-1, 0)};
  const StepEstimate e = estimate_steps(ts);
  // Compaction takes 8000 steps on average (6000 and 10000).
  CHECK(e.done == (6000.0 + 100000.0) + (10000.0 + 25000.0) + 1000.0);
  CHECK(e.left == 75000.0 + (8000.0 - 1000.0 + 100000.0) + (8000.0 + 100000.0));
}

TEST_CASE("compaction longer than the estimate: never negative, and nothing run says so") {
  const std::vector<TestProgress> ts{test_at(2, 6000), test_at(0, 9000)};
  CHECK(estimate_steps(ts).left == 100000.0);
  CHECK(time_left_text(0.0, estimate_steps(std::vector<TestProgress>{test_at(-1, 0)})) == "0.0 s, ~? s left");
}

TEST_CASE("steps count by their cost: a cheap test's steps do not weigh like a costly one's") {
  // One costly test (3 bodies' worth a step) done, one cheap test not started.
  TestProgress done = test_at(2, 8000), next = test_at(-1, 0);
  done.step_cost = 3.0;
  next.step_cost = 1.0;
  const StepEstimate e = estimate_steps(std::vector<TestProgress>{done, next});
  CHECK(e.done == 3.0 * (8000.0 + 100000.0));
  CHECK(e.left == 1.0 * (8000.0 + 100000.0));
  // 324 s for the costly one: the cheap one takes a third of that.
  CHECK(time_left_text(324.0, e) == "324 s, ~108 s left");
}
