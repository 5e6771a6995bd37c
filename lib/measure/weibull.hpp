// Weibull statistics of grain strengths (docs/model.md section 9): survival
// probabilities by rank, the maximum-likelihood fit of the two-parameter
// Weibull distribution P_s(sigma) = exp(-(sigma / sigma_0)^m) with intervals
// from the observed Fisher information, and straight-line fits (the size
// effect, log sigma_0 against log d).
#pragma once
#include <span>
#include <vector>

namespace breccia {

/// Survival probability of the i-th smallest of n strengths (i = 1..n), by
/// the mean-rank-like position of Hazen: P_s = 1 - (i - 0.5) / n.
double survival_probability(int i, int n);

struct WeibullFit {
  int n = 0;
  double m = 0.0;          ///< modulus
  double sigma0 = 0.0;     ///< scale, in the strengths' unit (the stress at P_s = 1/e)
  double se_m = 0.0, se_sigma0 = 0.0;  ///< standard errors from the observed Fisher information
  double m_lo = 0.0, m_hi = 0.0;       ///< the confidence interval of m
  double sigma0_lo = 0.0, sigma0_hi = 0.0;
  int iterations = 0;      ///< Newton steps on the profile equation
  bool ok = false;         ///< false: fewer than 2 strengths, a value <= 0, all equal, or no convergence
};

/// Maximum likelihood: m solves the profile equation
///   g(m) = sum x^m ln x / sum x^m - 1/m - mean(ln x) = 0
/// (g increases with m, so its root is unique), by Newton's method from
/// m = 1.28 / sd(ln x); then sigma_0 = (mean x^m)^(1/m). Intervals at
/// `confidence` (two-sided, normal quantile) on log m and log sigma_0, so
/// that both stay positive: exp(ln m +- z se_m / m).
WeibullFit fit_weibull(std::span<const double> strengths, double confidence = 0.95);

struct LineFit {
  int n = 0;
  double slope = 0.0, intercept = 0.0;
  double se_slope = 0.0;  ///< from the residuals (n >= 3), else 0
  bool ok = false;        ///< false: fewer than 2 points or all x equal
};

/// Least squares y = intercept + slope x.
LineFit fit_line(std::span<const double> x, std::span<const double> y);

/// The coefficient of determination of a fit over its points: 1 - SS_res /
/// SS_tot (1 when every y is equal and fitted exactly, 0 for a failed fit).
double line_r2(std::span<const double> x, std::span<const double> y, const LineFit& fit);

/// The two-sided normal quantile: z with P(|Z| < z) = confidence (1.95996 at 0.95).
double normal_quantile_two_sided(double confidence);

}  // namespace breccia
