#include "measure/weibull.hpp"

#include <algorithm>
#include <cmath>

namespace breccia {
namespace {

// Sums S_k = sum y^m (ln y)^k, k = 0, 1, 2, of y = x / x_max (<= 1, so y^m
// never overflows; the profile equation does not change under a scaling).
struct PowerSums {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
};
PowerSums power_sums(std::span<const double> lny, double m) {
  PowerSums p;
  for (const double l : lny) {
    const double e = std::exp(m * l);
    p.s0 += e;
    p.s1 += e * l;
    p.s2 += e * l * l;
  }
  return p;
}

}  // namespace

double survival_probability(int i, int n) { return 1.0 - (i - 0.5) / n; }

double normal_quantile_two_sided(double confidence) {
  // Bisection on erf: z with erf(z / sqrt 2) = confidence.
  double lo = 0.0, hi = 40.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (std::erf(mid / std::sqrt(2.0)) < confidence ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

WeibullFit fit_weibull(std::span<const double> x, double confidence) {
  WeibullFit f;
  f.n = static_cast<int>(x.size());
  if (f.n < 2 || !(confidence > 0.0 && confidence < 1.0)) return f;
  double xmax = 0.0;
  for (const double v : x) {
    if (!(v > 0.0) || !std::isfinite(v)) return f;
    xmax = std::max(xmax, v);
  }
  std::vector<double> lny;
  double mean = 0.0;
  for (const double v : x) lny.push_back(std::log(v / xmax));
  for (const double l : lny) mean += l / f.n;
  double var = 0.0;
  for (const double l : lny) var += (l - mean) * (l - mean) / (f.n - 1);
  if (!(var > 0.0)) return f;
  // sd(ln x) = pi / (m sqrt 6) for a Weibull variable: the start.
  double m = 1.2825 / std::sqrt(var);
  bool converged = false;
  for (f.iterations = 0; f.iterations < 100 && !converged; ++f.iterations) {
    const PowerSums p = power_sums(lny, m);
    const double g = p.s1 / p.s0 - 1.0 / m - mean;
    const double dg = (p.s2 * p.s0 - p.s1 * p.s1) / (p.s0 * p.s0) + 1.0 / (m * m);
    double next = m - g / dg;
    if (!(next > 0.0)) next = 0.5 * m;  // Newton overshot below zero: g is increasing, the root is above
    converged = std::fabs(next - m) <= 1e-12 * m;
    m = next;
  }
  if (!converged || !std::isfinite(m)) return f;
  const PowerSums p = power_sums(lny, m);
  const double s = xmax * std::pow(p.s0 / f.n, 1.0 / m);
  // Observed information at the maximum (where sum z = n, z = (x / s)^m):
  //   J_mm = n / m^2 + sum z L^2, J_ss = n m^2 / s^2, J_ms = -(m / s) sum z L,
  // L = ln(x / s); the covariance is its inverse.
  double szl = 0.0, szl2 = 0.0;
  for (const double l : lny) {
    const double L = l + std::log(xmax / s), z = std::exp(m * L);
    szl += z * L;
    szl2 += z * L * L;
  }
  const double jmm = f.n / (m * m) + szl2, jss = f.n * m * m / (s * s), jms = -(m / s) * szl;
  const double det = jmm * jss - jms * jms;
  if (!(det > 0.0)) return f;
  f.m = m;
  f.sigma0 = s;
  f.se_m = std::sqrt(jss / det);
  f.se_sigma0 = std::sqrt(jmm / det);
  const double z = normal_quantile_two_sided(confidence);
  f.m_lo = m * std::exp(-z * f.se_m / m);
  f.m_hi = m * std::exp(z * f.se_m / m);
  f.sigma0_lo = s * std::exp(-z * f.se_sigma0 / s);
  f.sigma0_hi = s * std::exp(z * f.se_sigma0 / s);
  f.ok = true;
  return f;
}

LineFit fit_line(std::span<const double> x, std::span<const double> y) {
  LineFit l;
  l.n = static_cast<int>(std::min(x.size(), y.size()));
  if (l.n < 2) return l;
  double mx = 0.0, my = 0.0;
  for (int k = 0; k < l.n; ++k) {
    mx += x[k] / l.n;
    my += y[k] / l.n;
  }
  double sxx = 0.0, sxy = 0.0;
  for (int k = 0; k < l.n; ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  if (!(sxx > 0.0)) return l;
  l.slope = sxy / sxx;
  l.intercept = my - l.slope * mx;
  if (l.n >= 3) {
    double ssr = 0.0;
    for (int k = 0; k < l.n; ++k) {
      const double r = y[k] - l.intercept - l.slope * x[k];
      ssr += r * r;
    }
    l.se_slope = std::sqrt(ssr / (l.n - 2) / sxx);
  }
  l.ok = true;
  return l;
}

double line_r2(std::span<const double> x, std::span<const double> y, const LineFit& f) {
  const std::size_t n = std::min(x.size(), y.size());
  if (!f.ok || n == 0) return 0.0;
  double my = 0.0;
  for (std::size_t k = 0; k < n; ++k) my += y[k] / static_cast<double>(n);
  double res = 0.0, tot = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = y[k] - f.intercept - f.slope * x[k];
    res += r * r;
    tot += (y[k] - my) * (y[k] - my);
  }
  return tot > 0.0 ? 1.0 - res / tot : (res == 0.0 ? 1.0 : 0.0);
}

}  // namespace breccia
