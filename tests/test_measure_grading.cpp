// Grading curves, Marsal's B_g and Hardin's B_r against hand computation.
// Values are sums of a few exact terms; tolerance 1e-12 relative covers the
// log10 round-off (the hand results are exact multiples of log10 2).
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "measure/grading.hpp"

using namespace breccia;

TEST_CASE("grading curve: percent passing, strict finer-than") {
  const std::vector<double> sieves{1, 2, 4, 8};
  // areas 10 (d 0.5), 30 (d 2: exactly on a sieve, retained on it), 60 (d 5)
  const std::vector<GradingItem> it{{0.5, 10}, {2.0, 30}, {5.0, 60}};
  const GradingCurve c = grading_curve(it, sieves);
  CHECK(c.sizes == sieves);
  CHECK(c.percent_passing == std::vector<double>{10, 10, 40, 100});
  CHECK(grading_curve({}, sieves).percent_passing == std::vector<double>{0, 0, 0, 0});
  CHECK_THROWS_AS(grading_curve(it, std::vector<double>{2, 1}), std::invalid_argument);

  const auto s = log_spaced_sieves(0.001, 0.1, 5);
  REQUIRE(s.size() == 5);
  CHECK(s.front() == 0.001);
  CHECK(s.back() == 0.1);
  CHECK(s[2] == doctest::Approx(0.01).epsilon(1e-14));
  CHECK(s[1] == doctest::Approx(std::sqrt(0.001 * 0.01)).epsilon(1e-14));
}

TEST_CASE("identical curves: B_g = B_r = 0") {
  const std::vector<double> sieves{1, 2, 4, 8};
  const std::vector<GradingItem> it{{0.5, 10}, {3.0, 30}, {5.0, 60}};
  const GradingCurve c = grading_curve(it, sieves);
  CHECK(marsal_bg(c, c) == 0.0);
  CHECK(hardin_br(c, c, 1.0) == 0.0);
  CHECK(hardin_total_breakage(c, c, 1.5) == 0.0);
}

TEST_CASE("hand example: one size class half broken") {
  // Sieves 1, 2, 4, 8 (L = log10 2 per interval). Before: all area at d = 5
  // -> passing {0, 0, 0, 100}. After: half broken to d = 1.5 -> {0, 50, 50, 100}.
  const std::vector<double> sieves{1, 2, 4, 8};
  const GradingCurve before = grading_curve(std::vector<GradingItem>{{5.0, 100}}, sieves);
  const GradingCurve after = grading_curve(std::vector<GradingItem>{{5.0, 50}, {1.5, 50}}, sieves);
  CHECK(after.percent_passing == std::vector<double>{0, 50, 50, 100});
  // Marsal: retained (pan, 1, 2, 4, 8) before {0,0,0,100,0}, after {0,50,0,50,0};
  // positive differences: 100 - 50 on sieve 4 -> B_g = 50 %.
  CHECK(marsal_bg(before, after) == 50.0);
  CHECK(marsal_bg(after, before) == 50.0);  // sum of the other-signed differences

  // Hardin, cutoff 1 (curves linear in log10 d between sieves):
  // B_p = int (1 - f0) = L [1 + 1 + 1/2] = 2.5 L;
  // B_t = int (f1 - f0) = L [1/4 + 1/2 + 1/4] = L; B_r = 0.4.
  const double L = std::log10(2.0);
  CHECK(hardin_potential_breakage(before, 1.0) == doctest::Approx(2.5 * L).epsilon(1e-12));
  CHECK(hardin_total_breakage(before, after, 1.0) == doctest::Approx(L).epsilon(1e-12));
  CHECK(hardin_br(before, after, 1.0) == doctest::Approx(0.4).epsilon(1e-12));
  // Cutoff 2: B_p = 1.5 L, B_t = 0.75 L -> 0.5.
  CHECK(hardin_br(before, after, 2.0) == doctest::Approx(0.5).epsilon(1e-12));
  // Cutoff sqrt 2 (mid-interval on the log axis): f1 - f0 is 25 % there, so
  // [sqrt2, 2] adds (0.25+0.5)/2 * L/2; B_t = 0.1875 L + 0.75 L = 0.9375 L.
  // B_p = 0.5 L + 1.5 L = 2 L -> B_r = 0.46875.
  CHECK(hardin_br(before, after, std::sqrt(2.0)) == doctest::Approx(0.46875).epsilon(1e-12));
  CHECK_THROWS_AS(hardin_br(before, after, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(marsal_bg(before, grading_curve(std::vector<GradingItem>{{1, 1}},
                                                  std::vector<double>{1, 2})),
                  std::invalid_argument);
}

TEST_CASE("Hardin potential of a curve linear in log d") {
  // Passing rises linearly in x = log10 d from 0 at d = 1 to 100 % at d = 8
  // (x = 3L): B_p = int_0^3L (1 - x/3L) dx = 1.5 L with cutoff 1; equally
  // int b_p df = mean of log10(D) over a uniform x = 1.5 L.
  GradingCurve lin{{1, 2, 4, 8}, {0, 100.0 / 3, 200.0 / 3, 100}};
  CHECK(hardin_potential_breakage(lin, 1.0) == doctest::Approx(1.5 * std::log10(2.0)).epsilon(1e-12));
}
