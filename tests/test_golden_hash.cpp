// The golden hash: one small bonded scene that touches and runs above every
// parallel threshold (state/parallel.hpp) ends, after a fixed number of steps,
// at a committed state hash, whatever the thread count (1..4), the SIMD level
// (every one this CPU has) and a stop/restart through a checkpoint. The other
// determinism tests compare runs with each other; this one also catches a
// change that moves every run the same way.
//
// Updating the constant: only for a deliberate change of the physics or of
// the hash's encoding. Run this test, take the hash it prints for the
// reference run (1 thread, scalar), replace kGolden below, and say in the
// commit message which change moves the bits and why (docs/determinism.md).
#include <doctest/doctest.h>

#include <cstdint>
#include <string>

#include "collide/narrowphase.hpp"
#include "format/checkpoint.hpp"
#include "format/state_hash.hpp"
#include "bond_scene.hpp"
#include "scene.hpp"
#include "state/parallel.hpp"

using namespace breccia;

namespace {

const std::string kGolden = "027f2f1af38956f4";
constexpr int kSteps = 60, kStop = 25;

// 33 x 33 bases of four bonded squares: 4356 bodies and bonds, > 4000
// contacts from the first step; weak bonds, so that some break (81 in 60 steps).
World scene(int threads, SimdLevel simd) {
  World w = test::bonded_grid(33, 33, test::scaled_strength(8.0e4));
  w.config.threads = threads;
  w.config.simd = simd;
  return w;
}

bool has(SimdLevel l) { return resolve_simd(l) == l; }

std::string run(int threads, SimdLevel simd) {
  World w = scene(threads, simd);
  step_world(w, kSteps);
  return hash_hex(state_hash(w));
}

}  // namespace

TEST_CASE("the golden scene is above every parallel threshold and really touches") {
  World w = scene(1, SimdLevel::scalar);
  step_world(w, 1);
  const auto n = static_cast<std::int64_t>(w.bodies.size());
  CHECK(n > kParallelBroad);
  CHECK(n > kParallelTransform);
  CHECK(static_cast<std::int64_t>(w.bonds.size()) > kParallelItems);
  CHECK(static_cast<std::int64_t>(w.contacts.size()) > kParallelItems);
  CHECK(static_cast<std::int64_t>(w.scratch.live_pairs.size()) > kParallelItems);
  CHECK(w.wall_contacts.size() > 0);
  step_world(w, kSteps - 1);
  MESSAGE("bodies " << n << ", bonds " << w.bonds.size() << ", broken " << w.breaks.size() << ", contacts "
                    << w.contacts.size() << ", wall contacts " << w.wall_contacts.size());
  CHECK(w.breaks.size() > 0);                 // the failure path runs
  CHECK(w.breaks.size() < w.bonds.size() / 2);  // and the scene stays bonded
}

TEST_CASE("the golden hash, for 1 to 4 threads") {
  const std::string ref = run(1, SimdLevel::scalar);
  MESSAGE("reference hash (1 thread, scalar): " << ref);
  CHECK(ref == kGolden);
  for (int t = 2; t <= 4; ++t) CHECK_MESSAGE(run(t, SimdLevel::scalar) == kGolden, t << " threads");
}

TEST_CASE("the golden hash at AVX2" * doctest::skip(!has(SimdLevel::avx2))) {
  CHECK(run(1, SimdLevel::avx2) == kGolden);
  CHECK(run(3, SimdLevel::avx2) == kGolden);
}

TEST_CASE("the golden hash at AVX-512" * doctest::skip(!has(SimdLevel::avx512))) {
  CHECK(run(1, SimdLevel::avx512) == kGolden);
  CHECK(run(4, SimdLevel::avx512) == kGolden);
}

TEST_CASE("the golden hash through a stop and a restart from a checkpoint") {
  World w = scene(2, SimdLevel::automatic);
  step_world(w, kStop);
  LoadedCheckpoint c = decode_checkpoint(encode_checkpoint(w));
  c.world.config.threads = 3;  // a restart may run on another thread count
  step_world(c.world, kSteps - kStop);
  CHECK(hash_hex(state_hash(c.world)) == kGolden);
}
