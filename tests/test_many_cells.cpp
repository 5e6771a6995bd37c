// Many cells per grain (docs/model.md sections 1 and 4): 8, 16 and 32-cell
// grains split into valid convex cells that tile the grain, bonded on their
// shared edges into one piece; an assembly of 32-cell grains steps stably on
// the time step derived from its smallest cell and stiffest bonds; and that
// derived step against the analytic critical step of a two-cell bond.
#include <doctest/doctest.h>

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "bond_scene.hpp"
#include "geom/generate.hpp"
#include "geom/polygon.hpp"
#include "geom/split.hpp"
#include "protocol/assembly.hpp"
#include "protocol/biaxial.hpp"
#include "step/build.hpp"
#include "step/critical_dt.hpp"

using namespace breccia;

namespace {

using Poly = std::vector<Vec2>;
using Parts = std::vector<Poly>;
using Splitter = Parts (*)(std::span<const Vec2>, int, Rng&);

int root(std::vector<int>& p, int x) {
  while (p[static_cast<std::size_t>(x)] != x) x = p[static_cast<std::size_t>(x)];
  return x;
}

// The bond threshold of add_base_particle for n parts (step/build.cpp).
double bond_threshold(double fraction, double d, std::size_t n) {
  return n <= static_cast<std::size_t>(kSplitGrainScaledPieces)
             ? fraction * d
             : fraction * d * std::sqrt(kSplitGrainScaledPieces / static_cast<double>(n));
}

}  // namespace

TEST_CASE("8, 16 and 32-cell grains: convex cells tiling the grain, bonded on every shared edge, one piece") {
  const Splitter methods[2] = {split_voronoi, split_chords};
  const std::string names[2] = {"voronoi", "chords"};
  for (int m = 0; m < 2; ++m)
    for (const int k : {8, 16, 32}) {
      double worst_area = 0.0;
      for (std::uint64_t seed = 1; seed <= 25; ++seed) {
        Rng rng{seed, 0};
        const double d = rng.uniform(0.2, 0.4);
        const Poly base = random_angular_polygon(rng, 5, 8, d);
        const Parts parts = methods[m](base, k, rng);
        INFO(names[m] << " k = " << k << " seed " << seed);
        // Every requested cell (before the floor followed the mean cell, 16
        // and 32 stopped at about 14).
        REQUIRE(parts.size() == static_cast<std::size_t>(k));
        CHECK(check_tiling(base, parts) == "");
        const double area = signed_area(base);
        double sum = 0.0;
        for (const Poly& p : parts) {
          CHECK(validate_polygon(p) == "");  // convex, counter-clockwise, <= 16 vertices
          CHECK(signed_area(p) >= split_min_area_fraction(k) * area);
          sum += signed_area(p);
        }
        // Area to rounding: a few ulps of the area per cell.
        worst_area = std::fmax(worst_area, std::fabs(sum - area) / area);
        CHECK(std::fabs(sum - area) <= 1e-14 * area);

        // Bonds: exactly one on each shared edge above the threshold, none
        // elsewhere; with threshold 0, one on every shared edge.
        for (const double fraction : {0.05, 0.0}) {
          World w;
          const auto mat = add_material(w, Material{});
          BondSpec bs;
          bs.strength = add_bond_strength(w, BondStrength{});
          bs.min_edge_fraction = fraction;
          add_base_particle(w, parts, mat, bs);
          const double min_edge = bond_threshold(fraction, equivalent_diameter(area), parts.size());
          std::size_t expected = 0;
          for (const SharedEdge& e : shared_edges(parts, 0.0)) {
            const double len = length(e.p1 - e.p0);
            if (!(len > min_edge)) continue;
            ++expected;
            int found = 0;
            for (std::size_t b = 0; b < w.bonds.size(); ++b)
              if (w.bonds.i[b] == e.a && w.bonds.j[b] == e.b) {
                ++found;
                CHECK(w.bonds.length[b] == doctest::Approx(len).epsilon(1e-12));
              }
            CHECK(found == 1);
          }
          CHECK(w.bonds.size() == expected);
          if (fraction == 0.0) CHECK(expected == shared_edges(parts, 0.0).size());
          // The bonds hold the grain together: one piece.
          std::vector<int> p(parts.size());
          std::iota(p.begin(), p.end(), 0);
          for (std::size_t b = 0; b < w.bonds.size(); ++b)
            p[static_cast<std::size_t>(root(p, w.bonds.i[b]))] = root(p, w.bonds.j[b]);
          int pieces = 0;
          for (std::size_t i = 0; i < parts.size(); ++i) pieces += root(p, static_cast<int>(i)) == static_cast<int>(i);
          CHECK(pieces == 1);
        }
      }
      MESSAGE(names[m] << " k = " << k << ": worst relative area error " << worst_area);
    }
}

namespace {

// A few 32-cell grains in a box, falling under gravity onto the bottom wall.
BiaxialSpec cells32_spec() {
  BiaxialSpec s = paper_spec('B', 1e6);
  s.generation.count = 6;
  s.generation.region = Region::box;
  s.breakage.k_min = s.breakage.k_max = 32;
  s.step.gravity = {0.0, -9.81};
  return s;
}

}  // namespace

TEST_CASE("32-cell grains: the paper's dt is refused, the derived one steps stably") {
  BiaxialSpec s = cells32_spec();
  // The paper's series B step is unstable for 32 cells: their smallest cell
  // is a tenth of the 2-4 cell grains' (1.6 % of the grain against 5 %).
  {
    const World w = build_assembly(s);
    CHECK(w.bodies.size() == 6 * 32);
    const TimeStepCheck c = check_time_step(w);
    MESSAGE("paper dt " << s.step.dt << " s = " << c.ratio << " x the critical step of 32-cell grains");
    CHECK(c.unsafe);
    CHECK_THROWS_AS(BiaxialTest{s}, std::invalid_argument);
  }
  // Derived at the full critical step, with no damping (the harshest case:
  // the estimate must be a bound, not merely a typical value).
  s.dt_critical_fraction = 1.0;
  s.step.damp_t = s.step.damp_r = 0.0;
  World w = build_assembly(s);
  const TimeStepCheck c = check_time_step(w);
  CHECK(w.config.dt == c.dt_critical);
  CHECK(c.ratio == 1.0);
  CHECK(with_derived_time_step(s).step.dt == w.config.dt);  // what a campaign plans with
  // Each cell's start height: energy bound = potential energy released plus
  // the elastic energy the fall can store, all from m g h.
  double e_fall = 0.0, y_min = 1e300;
  for (std::size_t i = 0; i < w.bodies.size(); ++i) y_min = std::fmin(y_min, w.bodies.y[i]);
  for (std::size_t i = 0; i < w.bodies.size(); ++i) e_fall += w.bodies.mass[i] * 9.81 * (w.bodies.y[i] - y_min + 1.0);
  double ke_max = 0.0;
  const int steps = 4000;
  for (int n = 0; n < steps; ++n) {
    step_world(w);
    double ke = 0.0;
    for (std::size_t i = 0; i < w.bodies.size(); ++i)
      ke += 0.5 * (w.bodies.mass[i] * (w.bodies.vx[i] * w.bodies.vx[i] + w.bodies.vy[i] * w.bodies.vy[i]) +
                   w.bodies.inertia[i] * w.bodies.w[i] * w.bodies.w[i]);
    REQUIRE(std::isfinite(ke));
    ke_max = std::fmax(ke_max, ke);
  }
  MESSAGE("32-cell grains, dt = dt_crit = " << w.config.dt << " s: " << steps << " steps, " << w.contacts.size()
                                            << " contacts, max kinetic energy " << ke_max << " J of " << e_fall
                                            << " J available");
  CHECK(ke_max <= e_fall);   // an unstable mode would grow without bound
  CHECK(w.breaks.empty());   // Table 2's strengths: gravity breaks nothing
  CHECK(w.contacts.size() + w.wall_contacts.size() > 0);  // it did land
}

// Two square cells bonded on their shared edge, soft contacts so that the
// bond alone sets the step, and a shear spring ten times softer than the
// normal one so that the axial mode is the fastest: the two cells oscillate
// against each other on the normal spring k, a mass-spring of reduced mass
// m_eff = m / 2, omega = sqrt(k / m_eff) = sqrt(2 k / m). Leapfrog is stable
// for omega dt < 2: dt_crit = 2 / omega. (The other modes: bending
// omega^2 = 2 kr / I = k / m, coupled shear 5 ks / m = 0.5 k / m.)
TEST_CASE("the derived time step against the analytic critical step of a two-cell bond") {
  Material soft{};
  soft.kn = soft.ks = 1.0;
  const double k = 4.0e7;
  const test::BondedBar bar = test::bonded_bar(test::scaled_strength(1e30), 0.1, k, 0.1 * k, soft);
  const double omega = std::sqrt(k / (0.5 * bar.mass));
  const double dt_exact = 2.0 / omega;
  const double derived = derived_time_step(bar.w, 1.0);
  MESSAGE("two-cell bond: analytic dt_crit " << dt_exact << " s, derived " << derived << " s (ratio "
                                             << derived / dt_exact << ")");
  // A bound (it sums the rotational term of the anchor's lever arm,
  // 2 (kr + k a^2) / I = 4 k / m, to the translational one: sqrt(2/6)).
  CHECK(derived <= dt_exact);
  // By hand (critical_dt.hpp): omega^2 = 2 (2 kc + k) / m + 2 (2 kc r^2 + kr + k a^2) / I
  // = (16 kc + 6 k) / m with kc = 1 N/m, r^2 = s^2 / 2, a = s / 2, I = m s^2 / 6.
  CHECK(derived == doctest::Approx(dt_exact * std::sqrt(2.0 * k / (16.0 + 6.0 * k))).epsilon(1e-12));
  CHECK(derived_time_step(bar.w, 0.5) == 0.5 * check_time_step(bar.w).dt_critical);
  CHECK_THROWS_AS(derived_time_step(bar.w, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(derived_time_step(World{}, 0.5), std::invalid_argument);

  // The analytic value is the true limit: the axial mode, started from a
  // 1e-7 m gap, keeps its amplitude at 0.99 dt_crit and grows at 1.01.
  auto peak_gap = [&](double dt) {
    test::BondedBar b = bar;
    b.w.config.dt = dt;
    b.w.bodies.x[1] += 1e-7;
    double peak = 0.0;
    for (int n = 0; n < 3000 && peak < 1e-4; ++n) {  // stop at 1000 x the start
      step_world(b.w);
      peak = std::fmax(peak, std::fabs(b.w.bonds.fn[0]) / k);
    }
    return peak;
  };
  const double below = peak_gap(0.99 * dt_exact), above = peak_gap(1.01 * dt_exact);
  MESSAGE("peak gap / initial: " << below / 1e-7 << " at 0.99 dt_crit, " << above / 1e-7 << " at 1.01");
  // Stable: x_n = x_0 cos((n - 1/2) theta) / cos(theta / 2) with
  // sin(theta / 2) = omega dt / 2, an amplitude of 7.1 x_0 at 0.99; unstable:
  // |x| grows by 1.33 a step at 1.01, past 1000 x_0 in about 25 steps.
  CHECK(below <= 10.0 * 1e-7);
  CHECK(above >= 1e3 * 1e-7);
}

// A free 32-cell grain, its bonds built at rest, stepped on the step derived
// at the full critical fraction with no damping (the harshest case): nothing
// may move or break. The bonds' springs measure the anchors' total
// displacement, so at rest they carry rounding only; a step above the
// grain's true limit would amplify that rounding into motion, and a bonded
// pair wrongly taken as a contact would push the cells apart.
TEST_CASE("a bonded 32-cell grain at rest stays at rest on the derived time step") {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    Rng rng{seed, 0};
    const double d = 0.3;
    const Poly base = random_angular_polygon(rng, 5, 8, d);
    const Parts parts = split_voronoi(base, 32, rng);
    REQUIRE(parts.size() == 32);
    World w;
    Material mat{};
    mat.kn = mat.ks = 5.0e8;  // examples/crushable_sand_*.toml's contacts
    BondSpec bs;
    bs.lambda = 1.0;
    bs.strength = add_bond_strength(w, test::scaled_strength(3.5e6));
    add_base_particle(w, parts, add_material(w, mat), bs);
    REQUIRE(w.bonds.size() > 32);
    w.config.dt = derived_time_step(w, 1.0);
    const std::vector<double> x0 = w.bodies.x, y0 = w.bodies.y;
    double v_max = 0.0, f_max = 0.0;
    const int steps = 20000;
    for (int n = 0; n < steps; ++n) {
      step_world(w);
      for (std::size_t i = 0; i < w.bodies.size(); ++i)
        v_max = std::fmax(v_max, std::hypot(w.bodies.vx[i], w.bodies.vy[i]) + std::fabs(w.bodies.w[i]) * d);
    }
    double moved = 0.0;
    for (std::size_t i = 0; i < w.bodies.size(); ++i)
      moved = std::fmax(moved, std::hypot(w.bodies.x[i] - x0[i], w.bodies.y[i] - y0[i]));
    for (std::size_t b = 0; b < w.bonds.size(); ++b)
      f_max = std::fmax(f_max, std::hypot(w.bonds.fn[b], w.bonds.fs[b]));
    INFO("seed " << seed);
    MESSAGE("32 cells, " << w.bonds.size() << " bonds, dt " << w.config.dt << " s, " << steps << " steps: moved "
                         << moved << " m, max speed " << v_max << " m/s, max bond force " << f_max << " N, "
                         << w.contacts.size() << " zero-depth contacts");
    CHECK(w.breaks.empty());
    // Cells touching along an edge too short for a bond, or at a vertex, are
    // contacts of zero depth: they must carry nothing.
    double fc_max = 0.0;
    for (std::size_t c = 0; c < w.contacts.size(); ++c)
      fc_max = std::fmax(fc_max, std::fabs(w.contacts.fn[c]) + std::fabs(w.contacts.ft[c]));
    CHECK(fc_max < 1e-3);
    // Rounding of the anchors (1e-17 m) against a 0.3 m grain: a motion of a
    // nanometre would be eight orders of magnitude above it.
    CHECK(moved < 1e-9);
    CHECK(v_max < 1e-8);
    CHECK(f_max < 1e-3);  // N, against bond strengths of about 1e5 N
  }
}
