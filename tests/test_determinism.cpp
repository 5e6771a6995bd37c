// Determinism: the same bits for any thread count, skin, and in-process repeat
// (docs/determinism.md).
#include <doctest/doctest.h>

#include "io/state_hash.hpp"
#include "scene.hpp"

using namespace breccia;

namespace {
std::uint64_t run(int threads, double skin, int steps) {
  World w = test::pile(300, 11);
  w.config.threads = threads;
  w.config.skin = skin;
  step_world(w, steps);
  return state_hash(w);
}
}  // namespace

TEST_CASE("the same final hash for 1 and 2 threads, two skins, and two runs") {
  const int steps = 3000;
  const std::uint64_t ref = run(1, 0.0, steps);
  CHECK(run(2, 0.0, steps) == ref);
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
