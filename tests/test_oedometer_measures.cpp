// The oedometer's measures on hand-made inputs with known answers: Hardin's
// B_r on a hand grading curve against the area computed by hand, 0 without
// breakage; Einav's B_r* 0 at the start and 1 at the ultimate grading; the
// fractal dimension of a synthetic power-law size set; the yield stress,
// C_c and C_s of a synthetic bilinear e-log sigma curve.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "measure/compression.hpp"
#include "measure/fractal.hpp"
#include "measure/grading.hpp"

using namespace breccia;

TEST_CASE("Hardin's B_r on a hand grading curve is the hand-computed area, and 0 without breakage") {
  // Sieves 1, 10, 100 mm (d_cut = 1 mm): two decades. The initial sample is
  // all between 10 and 100 mm: passing 0, 0, 100 %. The current one has 40 %
  // finer than 10 mm: passing 0, 40, 100 %.
  // B_p = int (1 - f0) dlog d = decade 1: 1 (f0 = 0 from 1 to 10 mm) +
  //       decade 2: mean of (1 - 0, 1 - 1) = 0.5  => 1.5
  // B_t = int (f - f0) dlog d = decade 1: mean of (0, 0.4) = 0.2 +
  //       decade 2: mean of (0.4, 0) = 0.2       => 0.4
  // B_r = 0.4 / 1.5 = 0.2667.
  const GradingCurve f0{{1e-3, 1e-2, 1e-1}, {0.0, 0.0, 100.0}};
  const GradingCurve f{{1e-3, 1e-2, 1e-1}, {0.0, 40.0, 100.0}};
  CHECK(hardin_potential_breakage(f0, 1e-3) == doctest::Approx(1.5));
  CHECK(hardin_total_breakage(f0, f, 1e-3) == doctest::Approx(0.4));
  CHECK(hardin_br(f0, f, 1e-3) == doctest::Approx(0.4 / 1.5));
  CHECK(hardin_br(f0, f0, 1e-3) == 0.0);
}

TEST_CASE("Einav's B_r*: 0 at the initial grading, 1 at the ultimate one, the hand value between") {
  const std::vector<double> sieves{1e-3, 1e-2, 1e-1};
  const GradingCurve u = fractal_grading(sieves, 0.5);
  // F_u(10 mm) = (sqrt(0.01) - sqrt(0.001)) / (sqrt(0.1) - sqrt(0.001)) = 0.2434
  CHECK(u.percent_passing[1] == doctest::Approx(100.0 * (0.1 - std::sqrt(1e-3)) / (std::sqrt(0.1) - std::sqrt(1e-3))));
  CHECK(u.percent_passing.front() == 0.0);
  CHECK(u.percent_passing.back() == 100.0);
  const GradingCurve f0{sieves, {0.0, 0.0, 100.0}};
  const GradingCurve f{sieves, {0.0, 12.17, 100.0}};
  CHECK(einav_br(f0, f0, u, 1e-3) == 0.0);
  CHECK(einav_br(f0, u, u, 1e-3) == doctest::Approx(1.0));
  // The areas of trapezoids: (f - f0) at the middle sieve only, so B_r* is
  // the ratio of the middle values, 12.17 / 24.34 = 0.5.
  CHECK(einav_br(f0, f, u, 1e-3) == doctest::Approx(12.17 / u.percent_passing[1]));
  CHECK_THROWS_AS(fractal_grading(sieves, 0.0), std::invalid_argument);
}

TEST_CASE("the fractal dimension of a synthetic power-law size set is recovered") {
  // N(>= d) = n (d / d_min)^-D exactly at ranks i = 1..n: d_i = d_min (i / n)^(-1/D).
  for (const double D : {1.2, 1.5, 2.4}) {
    const int n = 400;
    std::vector<double> d;
    for (int i = 1; i <= n; ++i) d.push_back(0.01 * std::pow(static_cast<double>(i) / n, -1.0 / D));
    const FractalFit f = fractal_dimension(d);
    REQUIRE(f.ok);
    CHECK(f.points == n);
    CHECK(f.dimension == doctest::Approx(D).epsilon(1e-9));
    CHECK(f.r2 == doctest::Approx(1.0));
  }
  // Ties count once, at their last rank; fewer than 3 sizes: no fit.
  CHECK(fractal_dimension(std::vector<double>{0.1, 0.1, 0.2}).points == 2);
  CHECK_FALSE(fractal_dimension(std::vector<double>{0.1, 0.2}).ok);
  CHECK_FALSE(fractal_dimension(std::vector<double>{0.1, 0.0, -1.0, 0.2}).ok);
}

TEST_CASE("the yield stress, C_c and C_s of a synthetic bilinear e-log sigma curve are recovered") {
  // e = 0.30 - 0.02 log10(s / 0.25 MPa) up to the yield at 4 MPa, then the
  // normal compression line of C_c = 0.15 to 64 MPa; unloading with C_s = 0.01.
  const double sy = 4e6, cc = 0.15, cr = 0.02, cs = 0.01;
  auto e_of = [&](double s) {
    const double ey = 0.30 - cr * std::log10(sy / 0.25e6);
    return s <= sy ? 0.30 - cr * std::log10(s / 0.25e6) : ey - cc * std::log10(s / sy);
  };
  std::vector<double> ls, le, us, ue;
  for (int k = 0; k <= 16; ++k) {
    ls.push_back(0.25e6 * std::exp2(0.5 * k));
    le.push_back(e_of(ls.back()));
  }
  for (int k = 15; k >= 0; --k) {
    us.push_back(ls[k]);
    ue.push_back(le.back() + cs * std::log10(64e6 / us.back()));
  }
  const CompressionCurve c = analyse_compression(ls, le, us, ue);
  REQUIRE(c.yield_point == 8);
  CHECK(c.yield_stress == doctest::Approx(sy));
  REQUIRE(c.cc.ok);
  CHECK(c.cc.index == doctest::Approx(cc));
  CHECK(c.cc.r2 == doctest::Approx(1.0));
  CHECK(c.cc.points == 9);
  CHECK(c.cc.from == doctest::Approx(sy));
  CHECK(c.cc.to == doctest::Approx(64e6));
  REQUIRE(c.cs.ok);
  CHECK(c.cs.index == doctest::Approx(cs));
  CHECK(c.cs.points == 17);
  CHECK(c.cs.from == doctest::Approx(0.25e6));
  CHECK(c.cs.to == doctest::Approx(64e6));
  // A straight line has no yield; nor do two points.
  std::vector<double> line;
  for (const double s : ls) line.push_back(0.3 - 0.05 * std::log10(s));
  CHECK(analyse_compression(ls, line, {}, {}).yield_point < 0);
  CHECK(analyse_compression(std::vector<double>{1e6, 2e6}, std::vector<double>{0.3, 0.2}, {}, {}).yield_point < 0);
}
