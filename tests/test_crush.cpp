// Single-grain crushing (protocol/crush.hpp): a two-cell grain whose bond
// fails in tension at the force computed by hand from the bond law; a
// generated grain splits; the speed rule is quasi-static; the same bits on 1
// and 2 threads, at the scalar SIMD level and after a restart mid-crush.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "format/checkpoint.hpp"
#include "format/crush_blob.hpp"
#include "format/state_hash.hpp"
#include "measure/sample.hpp"
#include "protocol/crush.hpp"
#include "step/weibull_strength.hpp"
#include "simd_levels.hpp"
#include "test_dir.hpp"

using namespace breccia;

TEST_CASE("a two-cell grain breaks in tension at the peak force computed from the bond law") {
  // The grain: the triangle (-b, 0), (b, 0), (0, H), cut along x = 0 into two
  // right triangles joined by one bond on the edge (0, 0)-(0, H): Lb = H.
  // Frictionless platens press the apex (top) and the base (bottom).
  //
  // By hand, for rigid cells. By symmetry each half carries P = F / 2 at the
  // apex (x = 0) and P on its half of the base, whose contact resultant is
  // at the middle, x = -b / 2 for the left half. Frictionless platens push
  // only vertically, so the bond carries no normal force (Fn = 0) and no
  // shear (the two vertical loads balance), only the couple of the two
  // loads about its midpoint: M = P b / 2. The beam formula of the bond law
  // (docs/model.md section 3) gives
  //     sigma_tension = Fn / Lb + 6 |M| / Lb^2 = 3 P b / H^2,
  // the same as sigma_compression, and tension is checked first. So the bond
  // fails in tension when 3 P b / H^2 = sigma_t:
  //     F_peak = 2 P = 2 sigma_t H^2 / (3 b).
  // H = 0.1 m, b = 0.05 m, sigma_t = 1 MPa: F_peak = 1.3333e5 N/m.
  //
  // What the rigid-cell calculation leaves out, each under 0.1 % here:
  // - the apex contact's resultant sits at the centroid of its overlap
  //   triangle, delta / 6 off the axis. The apex's chord (delta / 2) is below
  //   the contact law's l_min = 0.01 r (r = 0.069 m, the half's bounding
  //   radius), so its depth is area / l_min and P = kn delta^2 / (4 l_min):
  //   delta = sqrt(4 P l_min / kn) = 1.4e-4 m with kn = 1e10 N/m, and
  //   delta / 6 against the lever arm b / 2 = 0.025 m is 0.09 %;
  // - each half turns by M / (2 kr), kr = lambda kn H^2 / 12, which tilts its
  //   base contact and moves the resultant inwards by b^3 / (4 lambda H^2):
  //   b^2 / (2 lambda H^2) of the arm, 0.06 % with lambda = 200.
  // Both shorten the arm, so the measured force is above the hand value by
  // about 0.15 %. The platens close at 2 mm/s (the speed rule's 14x): still
  // 10^4 wave transits across the grain to failure.
  CrushSpec s;
  s.base = paper_spec('B', 1e6);
  s.base.name = "two-cells";
  s.base.breakage.strength = BondStrength{1e6, 1e8, 1e8, 1.6};  // sigma_t, sigma_c, c, mu_b
  s.base.material.kn = s.base.material.ks = 1e10;
  s.base.breakage.lambda = 200.0;
  s.settings.platen_friction = 0.0;
  s.settings.platen_speed = 2e-3;
  const double b = 0.05, H = 0.1, sigma_t = s.base.breakage.strength.sigma_t;
  const std::vector<std::vector<Vec2>> cells{{{-b, 0.0}, {0.0, 0.0}, {0.0, H}}, {{0.0, 0.0}, {b, 0.0}, {0.0, H}}};
  s.diameter = std::sqrt(4.0 * b * H / std::numbers::pi);  // the equivalent diameter of the triangle
  CrushTest t(s, cells);
  REQUIRE(t.world().bonds.size() == 1);
  CHECK(t.world().bonds.length[0] == doctest::Approx(H));
  while (!t.done()) t.step();
  const double hand = 2.0 * sigma_t * H * H / (3.0 * b);
  INFO("hand " << hand << " N/m, first break at " << t.state().first_break_force << ", peak " << t.state().peak_force
               << ", steps " << t.state().steps);
  REQUIRE(t.world().breaks.size() == 1);
  CHECK(t.world().breaks[0].mode == BreakMode::tension);
  CHECK(t.state().first_break_force == doctest::Approx(hand).epsilon(0.003));
  CHECK(t.state().first_break_force > hand);
  // Two halves: the grain has split, and the test ends at the break.
  CHECK(t.state().end == CrushEnd::split);
  CHECK(t.state().peak_force == t.state().first_break_force);
  CHECK(t.state().largest_fragment == doctest::Approx(0.5));

  // Ended by the force drop alone: once the bond is gone each half stands on
  // its inner corner under the apex, and the two lean on each other there
  // for a moment (a three-hinge arch): the force rises by about 1 % more
  // before they slide apart and it drops by force_drop.
  s.settings.split_fraction = 0.4;
  CrushTest u(s, cells);
  while (!u.done()) u.step();
  INFO("force drop only: peak " << u.state().peak_force << ", end " << crush_end_name(u.state().end));
  CHECK(u.state().end == CrushEnd::force_drop);
  CHECK(u.state().first_break_force == t.state().first_break_force);
  CHECK(u.state().peak_force >= u.state().first_break_force);
  CHECK(u.state().peak_force == doctest::Approx(hand).epsilon(0.02));
  CHECK(u.force() < (1.0 - s.settings.force_drop) * u.state().peak_force);
}

namespace {

// A generated grain of 12 cells at the paper's series B bond law (strengths
// 35 / 350 / 75 MPa over 10), contacts 100x stiffer than the paper's (as
// examples/crushing.toml).
CrushSpec generated_spec(int grain) {
  CrushSpec s;
  s.base = paper_spec('B', 1e6);
  s.base.name = "crush_g" + std::to_string(grain);
  s.base.material.kn = s.base.material.ks = 2e9;
  s.base.breakage.lambda = 1.0;
  s.base.breakage.k_min = s.base.breakage.k_max = 12;
  s.base.breakage.strength = BondStrength{3.5e6, 35e6, 7.5e6, 1.6};
  s.diameter = 0.1;
  s.grain_index = grain;
  return s;
}

std::uint64_t crush_to_end(CrushTest& t) {
  while (!t.done()) t.step();
  return state_hash(t.world());
}

}  // namespace

TEST_CASE("a generated grain splits: its force drops or its pieces part after the peak, its fragments are found") {
  CrushTest t(generated_spec(0));
  CHECK(t.world().bodies.size() >= 10);
  CHECK(t.warning().empty());
  crush_to_end(t);
  INFO("steps " << t.state().steps << ", peak " << t.state().peak_force << " N/m at " << t.state().peak_displacement
                << " m, breaks " << t.world().breaks.size());
  CHECK(t.state().end != CrushEnd::max_displacement);
  CHECK(t.state().peak_force > 0.0);
  if (t.state().end == CrushEnd::force_drop)
    CHECK(t.force() < (1.0 - t.spec().settings.force_drop) * t.state().peak_force);
  else
    CHECK(t.state().largest_fragment < t.spec().settings.split_fraction);
  CHECK(t.world().breaks.size() >= 1);
  CHECK(world_fragments(t.world()).count >= 2);
  // The platens stay apart and every cell between them.
  CHECK(t.displacement() < 0.3 * t.spec().diameter);
}

TEST_CASE("the speed rule is quasi-static: three times slower, the same strength within 1 %") {
  // (Over 30 grains of examples/crushing.toml: the largest change 0.8 %,
  // the median 0.04 %; three times faster, up to 9 %: docs/model.md section 9.)
  for (const int grain : {2, 3}) {
    CrushSpec s = generated_spec(grain);
    CrushTest a(s);
    crush_to_end(a);
    s.settings.speed_fraction /= 3.0;
    CrushTest b(s);
    crush_to_end(b);
    INFO("grain " << grain << ": peak " << a.state().peak_force << " and, 3x slower, " << b.state().peak_force);
    CHECK(b.state().peak_force == doctest::Approx(a.state().peak_force).epsilon(0.01));
    CHECK(b.state().steps > 2 * a.state().steps);
  }
}

TEST_CASE("with uniform strengths a grain twice the size is the same grain: sigma = F / d does not change") {
  // Every stiffness and strength is per unit thickness, so a grain scaled by
  // 2 (its shape, cells and platens) has forces x 2, masses x 4 and a time
  // step x 2; with the damping rates halved (c dt, the damping per step, kept)
  // it is the same crush to rounding: sigma = F / d and the strain at the
  // peak as for the small one. Damping at a fixed rate is what is not
  // scale-free (docs/validation.md section 6).
  for (const int grain : {4, 5}) {
    CrushSpec s = generated_spec(grain);
    CrushTest a(s);
    crush_to_end(a);
    s.diameter *= 2.0;
    s.base.step.damp_t /= 2.0;
    s.base.step.damp_r /= 2.0;
    CrushTest b(s);
    crush_to_end(b);
    INFO("grain " << grain << ": sigma " << a.stress() << " and " << b.stress());
    CHECK(b.state().peak_force / b.spec().diameter ==
          doctest::Approx(a.state().peak_force / a.spec().diameter).epsilon(1e-9));
    CHECK(b.state().peak_displacement / b.spec().diameter ==
          doctest::Approx(a.state().peak_displacement / a.spec().diameter).epsilon(1e-9));
    CHECK(b.state().steps == a.state().steps);
  }
}

TEST_CASE("a crush gives the same bits on 1 and 2 threads, at every SIMD level, and after a restart in its middle") {
  const CrushSpec spec = generated_spec(1);
  CrushTest ref(spec);
  const std::uint64_t want = crush_to_end(ref);
  const std::int64_t peak = ref.state().peak_step, first = ref.state().first_break_step;
  REQUIRE(first > 0);
  {
    CrushSpec two = spec;
    two.base.step.threads = 2;
    CrushTest t(two);
    CHECK(crush_to_end(t) == want);
    // Every kernel level the machine has (the reference ran at its best).
    two.base.step.threads = 1;
    for (const SimdLevel l : test::simd_levels()) {
      INFO("SIMD level " << static_cast<int>(l));
      two.base.step.simd = l;
      CrushTest u(two);
      CHECK(crush_to_end(u) == want);
    }
  }
  const std::string path = fresh_test_dir("crush", "restart") + "/ckpt.brc";
  // Before the first break, at it (mid-split) and between it and the end.
  for (const std::int64_t k : {first / 2, first, (first + ref.world().step) / 2}) {
    INFO("restart at step " << k << " (first break " << first << ", peak " << peak << ")");
    CrushTest a(spec);
    while (a.world().step < k) a.step();
    save_checkpoint(path, a.world(), encode_crush({a.spec(), a.state()}));
    LoadedCheckpoint l = load_checkpoint(path);
    const CrushImage img = decode_crush(l.protocol_blob);
    CrushTest b(img.spec, std::move(l.world), img.state);
    CHECK(crush_to_end(b) == want);
    CHECK(b.state().peak_force == ref.state().peak_force);
    CHECK(b.state().steps == ref.state().steps);
  }
}

TEST_CASE("a bond strength law is applied to the grain as built, with factors of the grain's own stream") {
  CrushSpec s = generated_spec(0);
  CrushTest plain(s);
  CHECK_FALSE(per_bond_strengths(plain.world()));
  s.base.breakage.weibull.modulus = 5.0;
  s.base.breakage.weibull.reference_diameter = 0.1;
  const CrushTest a(s), again(s);
  REQUIRE(per_bond_strengths(a.world()));
  const std::vector<double> f = strength_factors(a.world());
  CHECK(f.size() == a.world().bonds.size());
  CHECK(*std::min_element(f.begin(), f.end()) < *std::max_element(f.begin(), f.end()));
  CHECK(strength_factors(again.world()) == f);
  // Grain 1 of the same size: the same law, other factors.
  s.grain_index = 1;
  const CrushTest other(s);
  CHECK(strength_factors(other.world()) != f);
}

TEST_CASE("a crush is refused with breakage off, bonds that never break or one cell, naming what is wrong") {
  CrushSpec s = generated_spec(0);
  s.base.breakage.enabled = false;
  CHECK_THROWS_WITH_AS(CrushTest{s}, doctest::Contains("breakage"), std::invalid_argument);
  s = generated_spec(0);
  make_unbreakable(s.base);
  CHECK_THROWS_WITH_AS(CrushTest{s}, doctest::Contains("never break"), std::invalid_argument);
  s = generated_spec(0);
  s.base.breakage.k_min = 1;
  CHECK_THROWS_WITH_AS(CrushTest{s}, doctest::Contains("subparticles"), std::invalid_argument);
}
