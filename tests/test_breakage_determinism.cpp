// Determinism with breakage: a bonded assembly crushed until many bonds break
// gives the same final state hash and the same break-event list, field by
// field and bit for bit, with 1 and 2 threads (docs/determinism.md).
//
// The assembly is sized so that the threaded paths really run: the bond stage
// parallelises above 1024 bonds, the gather and integration above 1024 bodies,
// the contact forces above 1024 contacts, the narrow phase above 512 pairs
// (lib/step/step.cpp, lib/collide/narrowphase.cpp). 400 base particles of 4
// Voronoi parts each give 1600 bodies and about 1900 bonds; packed at a pitch
// below their size they start with overlaps (over 1024 contacts) whose forces
// break bonds at once, while four walls close in.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "geom/generate.hpp"
#include "geom/rng.hpp"
#include "geom/split.hpp"
#include "format/state_hash.hpp"
#include "step/build.hpp"

using namespace breccia;

namespace {

World assembly() {
  World w;
  const auto m = add_material(w, Material{});
  const double st = 5e5;  // weak bonds (Table 2 ratios): breaks within a few hundred steps
  add_bond_strength(w, BondStrength{st, 10.0 * st, 75.0 / 35.0 * st, 1.6});
  Rng rng{99, 0};
  const int cols = 20, rows = 20;
  const double d = 0.1, pitch = 0.95 * d;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      auto base = random_angular_polygon(rng, 6, 9, d * rng.uniform(0.9, 1.0));
      const Vec2 at{pitch * (c + 0.5), pitch * (r + 0.5)};
      for (Vec2& v : base) v = v + at;
      add_base_particle(w, split_voronoi(base, 4, rng), m, BondSpec{});
    }
  add_box_walls(w, 0.0, 0.0, pitch * cols, pitch * rows, m);
  for (Wall& q : w.walls) q.velocity = 0.05;  // all four close in
  w.config.dt = 2e-5;
  w.config.damp_t = 150.0;  // the paper's series B damping
  w.config.damp_r = 900.0;
  return w;
}

struct Run {
  std::uint64_t hash;
  std::vector<BreakEvent> breaks;
  std::size_t bodies, bonds, max_contacts;
};

Run run(int threads, int steps) {
  World w = assembly();
  w.config.threads = threads;
  std::size_t max_contacts = 0;
  for (int n = 0; n < steps; ++n) {
    step_world(w);
    max_contacts = std::max(max_contacts, w.contacts.size());
  }
  return {state_hash(w), w.breaks, w.bodies.size(), w.bonds.size(), max_contacts};
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("breakage: the same final hash and break events for 1 and 2 threads") {
  const int steps = 200;
  const Run a = run(1, steps);
  // The threaded paths are exercised (see the header).
  CHECK(a.bodies > 1024);
  CHECK(a.bonds > 1024);
  CHECK(a.max_contacts > 1024);
  // Many bonds broke, over several steps.
  REQUIRE(a.breaks.size() >= 20);
  CHECK(a.breaks.front().step < a.breaks.back().step);
  const Run b = run(2, steps);
  CHECK(b.hash == a.hash);
  REQUIRE(b.breaks.size() == a.breaks.size());
  int differing = 0;
  for (std::size_t k = 0; k < a.breaks.size(); ++k) {
    const BreakEvent &x = a.breaks[k], &y = b.breaks[k];
    const bool same = x.step == y.step && same_bits(x.time, y.time) && x.bond == y.bond && x.base == y.base &&
                      x.i == y.i && x.j == y.j && x.mode == y.mode && same_bits(x.sigma_tension, y.sigma_tension) &&
                      same_bits(x.sigma_compression, y.sigma_compression) && same_bits(x.tau, y.tau) &&
                      same_bits(x.sigma_n, y.sigma_n);
    if (!same) ++differing;
  }
  CHECK(differing == 0);
  // Events of one step are in bond order.
  for (std::size_t k = 1; k < a.breaks.size(); ++k)
    if (a.breaks[k].step == a.breaks[k - 1].step) CHECK(a.breaks[k].bond > a.breaks[k - 1].bond);
}
