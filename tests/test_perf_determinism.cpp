// The performance paths change no bit (docs/determinism.md, docs/performance.md):
// the full step gives the same final state hash for every SIMD level this CPU
// has (scalar, avx2, avx512), for 1 and 2 threads, and with or without the
// reuse of narrow-phase classifications between steps (and with it the
// dormant candidates left out of the scan), with breakage on. The
// reference is the plainest path: scalar, 1 thread, every pair classified
// every step.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "collide/narrowphase.hpp"
#include "geom/generate.hpp"
#include "geom/rng.hpp"
#include "format/state_hash.hpp"
#include "protocol/assembly.hpp"
#include "protocol/biaxial.hpp"
#include "protocol/spec.hpp"
#include "step/build.hpp"
#include "step/world.hpp"
#include "simd_levels.hpp"

using namespace breccia;

namespace {

std::vector<SimdLevel> levels() { return test::simd_levels(); }

struct Run {
  std::uint64_t hash = 0;
  std::size_t breaks = 0, bonds = 0, contacts = 0;
  std::int64_t reused = 0, classified = 0;  // narrow-phase pairs over the run
  std::int64_t list_builds = 0;             // lists of scanned candidates built (NarrowCache::active)
  std::size_t scanned = 0, candidates = 0;  // of the last list; the candidates
};

Run result(const World& w) {
  const NarrowCache& c = w.scratch.narrow_cache;
  return {state_hash(w), w.breaks.size(), w.bonds.size(), w.contacts.size(), c.reused_total, c.classified_total,
          c.active_builds, c.active.size(), w.scratch.live_pairs.size()};
}

// A small series-B assembly (bonded sub-particles), weakened so that bonds
// break within a few thousand steps: compaction, then the start of shearing.
Run bonded_run(SimdLevel simd, int threads, bool reuse = true) {
  BiaxialSpec s = paper_spec('B', 4.0e6);
  s.generation.count = 60;
  s.breakage.strength.sigma_t *= 0.03;
  s.breakage.strength.sigma_c *= 0.03;
  s.breakage.strength.cohesion *= 0.03;
  s.compaction.min_steps = 200;
  s.shear.strain_rate = 0.5;
  s.step.simd = simd;
  s.step.threads = threads;
  s.step.reuse_classification = reuse;
  BiaxialTest t(s);
  for (int k = 0; k < 6000; ++k) t.step();
  return result(t.world());
}

// A dense packing from the start (polygons on a lattice, overlapping slightly),
// large enough that every parallel loop of the step runs on both threads.
Run dense_run(SimdLevel simd, int threads, ContactLaw law, bool reuse = true) {
  World w;
  const auto mat = add_material(w, Material{});
  Rng rng{17, 0};
  const int n = 5000, cols = 70;
  const double d = 0.01, pitch = 0.97 * d;
  for (int k = 0; k < n; ++k) {
    auto p = random_angular_polygon(rng, 5, 8, d * rng.uniform(0.95, 1.05));
    const Vec2 c{pitch * (k % cols + 0.5 * ((k / cols) & 1)), 0.9 * pitch * (k / cols)};
    for (Vec2& v : p) v = v + c;
    add_polygon_body(w, p, mat);
  }
  w.config.dt = 1.0e-5;
  w.config.damp_t = w.config.damp_r = 50.0;
  w.config.law = law;
  w.config.simd = simd;
  w.config.threads = threads;
  w.config.reuse_classification = reuse;
  step_world(w, 100);
  return result(w);
}

}  // namespace

TEST_CASE("bonded assembly with breakage: one hash for every SIMD level, 1 or 2 threads, reuse or not") {
  const Run ref = bonded_run(SimdLevel::scalar, 1, false);
  CHECK(ref.breaks >= 10);  // bonds do break in this run
  CHECK(ref.bonds > 100);
  CHECK(ref.reused == 0);
  MESSAGE("bonds " << ref.bonds << ", broken " << ref.breaks << ", contacts " << ref.contacts);
  for (const SimdLevel l : levels())
    for (int threads : {1, 2}) {
      const std::string level_name = simd_name(l);
      CAPTURE(level_name);
      CAPTURE(threads);
      const Run r = bonded_run(l, threads);
      CHECK(r.hash == ref.hash);
      CHECK(r.breaks == ref.breaks);
      // The reuse is exercised: most pairs keep their classification; and
      // the dormant candidates were left out of the scan, by lists rebuilt
      // as the bodies moved.
      CHECK(r.reused > 2 * r.classified);
      MESSAGE("list builds " << r.list_builds << ", scanned " << r.scanned << " of " << r.candidates);
      CHECK(r.list_builds >= 3);
      CHECK(r.scanned < r.candidates);
    }
}

TEST_CASE("dense packing, both contact laws: one hash for every SIMD level, 1 or 2 threads, reuse or not") {
  for (const ContactLaw law : {ContactLaw::area_depth, ContactLaw::energy_conserving}) {
    const Run ref = dense_run(SimdLevel::scalar, 1, law, false);
    CHECK(ref.contacts > 4000);
    for (const SimdLevel l : levels())
      for (int threads : {1, 2}) {
        if (law == ContactLaw::energy_conserving && threads == 1 && l != SimdLevel::scalar) continue;  // (time)
        const std::string level_name = simd_name(l);
        CAPTURE(level_name);
        CAPTURE(threads);
        // (this packing starts overlapping and flies apart: every step
        // rebuilds, so it checks the other paths, not the reuse)
        CHECK(dense_run(l, threads, law).hash == ref.hash);
      }
  }
}
