// The maximum-likelihood Weibull fit (measure/weibull.hpp) recovers a known
// modulus and scale from synthetic Weibull samples, its 95 % intervals cover
// them about 95 % of the time, and its standard errors agree with the
// asymptotic ones of the two-parameter Weibull (Var m ~ 0.608 m^2 / n,
// Var sigma_0 ~ 1.109 sigma_0^2 / (n m^2)).
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "geom/rng.hpp"
#include "measure/weibull.hpp"

using namespace breccia;

namespace {

// Inverse CDF: P_s = exp(-(x / s)^m) = 1 - F, so x = s (-ln U)^(1/m), U in (0, 1].
std::vector<double> weibull_samples(std::uint64_t seed, int n, double m, double s) {
  Rng rng{seed, 0};
  std::vector<double> x;
  for (int k = 0; k < n; ++k) x.push_back(s * std::pow(-std::log(1.0 - rng.uniform()), 1.0 / m));
  return x;
}

}  // namespace

TEST_CASE("the fit recovers m and sigma_0 of a large synthetic sample, within its interval") {
  const double m = 8.0, s = 5e6;
  const auto x = weibull_samples(11, 5000, m, s);
  const WeibullFit f = fit_weibull(x);
  REQUIRE(f.ok);
  INFO("m " << f.m << " [" << f.m_lo << ", " << f.m_hi << "], sigma0 " << f.sigma0 << " [" << f.sigma0_lo << ", "
            << f.sigma0_hi << "], " << f.iterations << " Newton steps");
  CHECK(f.m_lo < m);
  CHECK(m < f.m_hi);
  CHECK(f.sigma0_lo < s);
  CHECK(s < f.sigma0_hi);
  CHECK(f.m == doctest::Approx(m).epsilon(0.04));
  CHECK(f.sigma0 == doctest::Approx(s).epsilon(0.01));
  CHECK(f.se_m * f.se_m * f.n / (f.m * f.m) == doctest::Approx(0.608).epsilon(0.1));
  CHECK(f.se_sigma0 * f.se_sigma0 * f.n * f.m * f.m / (f.sigma0 * f.sigma0) == doctest::Approx(1.109).epsilon(0.1));
  CHECK(f.iterations < 20);
}

TEST_CASE("the 95 % intervals of samples of 50 cover the true m and sigma_0 about 95 % of the time") {
  const double m = 6.0, s = 2.0;
  const int reps = 400;
  int cover_m = 0, cover_s = 0;
  double mean_m = 0.0;
  for (int r = 0; r < reps; ++r) {
    const WeibullFit f = fit_weibull(weibull_samples(1000 + r, 50, m, s));
    REQUIRE(f.ok);
    cover_m += f.m_lo < m && m < f.m_hi;
    cover_s += f.sigma0_lo < s && s < f.sigma0_hi;
    mean_m += f.m / reps;
  }
  INFO("coverage m " << cover_m << " / " << reps << ", sigma0 " << cover_s << " / " << reps << ", mean m " << mean_m);
  // The binomial sd of a 95 % coverage over 400 draws is 1.1 %.
  CHECK(cover_m >= 0.90 * reps);
  CHECK(cover_m <= 0.985 * reps);
  CHECK(cover_s >= 0.90 * reps);
  CHECK(cover_s <= 0.985 * reps);
  // The MLE of m is biased upwards by a few per cent at n = 50 (ASTM C1239).
  CHECK(mean_m > m);
  CHECK(mean_m < 1.06 * m);
}

TEST_CASE("survival probabilities by rank, a straight line, and inputs the fit cannot take") {
  CHECK(survival_probability(1, 10) == doctest::Approx(0.95));
  CHECK(survival_probability(10, 10) == doctest::Approx(0.05));
  const std::vector<double> lx{0.0, 1.0, 2.0, 3.0}, ly{1.0, 0.5, 0.0, -0.5};
  const LineFit l = fit_line(lx, ly);
  CHECK(l.ok);
  CHECK(l.slope == doctest::Approx(-0.5));
  CHECK(l.intercept == doctest::Approx(1.0));
  CHECK(l.se_slope == doctest::Approx(0.0));
  CHECK_FALSE(fit_weibull(std::vector<double>{1.0}).ok);
  CHECK_FALSE(fit_weibull(std::vector<double>{2.0, 2.0, 2.0}).ok);
  CHECK_FALSE(fit_weibull(std::vector<double>{1.0, -1.0, 2.0}).ok);
  CHECK_FALSE(fit_line(std::vector<double>{1.0, 1.0}, std::vector<double>{0.0, 1.0}).ok);
  CHECK(normal_quantile_two_sided(0.95) == doctest::Approx(1.959964).epsilon(1e-6));
}
