// Determinism: the same bits for any thread count, skin, and in-process repeat
// (docs/determinism.md), on a pile that touches from the first step and is
// above every parallel threshold (state/parallel.hpp), so that the parallel
// paths really run.
#include <doctest/doctest.h>

#include "format/state_hash.hpp"
#include "scene.hpp"
#include "state/parallel.hpp"

using namespace breccia;

namespace {

// 4500 polygons on a pitch of 0.9 diameters: most overlap a neighbour.
World packed() { return test::pile(4500, 11, 0.1, 0.9); }

std::uint64_t run(int threads, double skin, int steps) {
  World w = packed();
  w.config.threads = threads;
  w.config.skin = skin;
  step_world(w, steps);
  return state_hash(w);
}

}  // namespace

TEST_CASE("the determinism scene touches and runs above every parallel threshold") {
  World w = packed();
  step_world(w, 1);
  const auto n = static_cast<std::int64_t>(w.bodies.size());
  CHECK(n > kParallelBroad);
  CHECK(n > kParallelTransform);
  CHECK(static_cast<std::int64_t>(w.contacts.size()) > kParallelItems);
  CHECK(static_cast<std::int64_t>(w.scratch.live_pairs.size()) > kParallelItems);
  CHECK(w.wall_contacts.size() > 0);
  MESSAGE("bodies " << n << ", contacts " << w.contacts.size() << ", candidate pairs "
                    << w.scratch.live_pairs.size());
}

TEST_CASE("the same final hash for 1, 2 and 3 threads, two skins, and two runs") {
  const int steps = 150;
  const std::uint64_t ref = run(1, 0.0, steps);
  CHECK(run(2, 0.0, steps) == ref);
  CHECK(run(3, 0.0, steps) == ref);
  CHECK(run(1, 0.0, steps) == ref);
  // A larger skin rebuilds less often: a superset of candidates, same contacts.
  CHECK(run(1, 0.05, steps) == ref);
  CHECK(run(2, 0.002, steps) == ref);
}

TEST_CASE("the hash sees a one-ulp change of one body") {
  World a = test::pile(20, 3), b = test::pile(20, 3);
  b.bodies.x[7] = std::nextafter(b.bodies.x[7], 1e9);
  CHECK(state_hash(a) != state_hash(b));
}
