#include "measure/compression.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include "measure/weibull.hpp"

namespace breccia {
namespace {

// Below this a curvature (1 / decade) is rounding, not a bend: a straight line has no yield.
constexpr double kMinCurvature = 1e-6;

}  // namespace

double polyline_curvature(std::span<const double> x, std::span<const double> y, std::size_t k) {
  if (k == 0 || k + 1 >= x.size() || k + 1 >= y.size()) return 0.0;
  const double s1 = (y[k] - y[k - 1]) / (x[k] - x[k - 1]);
  const double s2 = (y[k + 1] - y[k]) / (x[k + 1] - x[k]);
  const double d1 = 0.5 * (s1 + s2), d2 = (s2 - s1) / (0.5 * (x[k + 1] - x[k - 1]));
  return d2 / std::pow(1.0 + d1 * d1, 1.5);
}

SlopeFit slope_fit(std::span<const double> sigma, std::span<const double> e) {
  SlopeFit f;
  std::vector<double> x;
  for (const double s : sigma) x.push_back(std::log10(s));
  const LineFit l = fit_line(x, e.first(std::min(e.size(), x.size())));
  f.points = l.n;
  if (!l.ok) return f;
  f.ok = true;
  f.index = -l.slope;
  f.r2 = line_r2(x, e, l);
  f.from = sigma.front();
  f.to = sigma[sigma.size() - 1];
  return f;
}

CompressionCurve analyse_compression(std::span<const double> load_sigma, std::span<const double> load_e,
                                     std::span<const double> unload_sigma, std::span<const double> unload_e) {
  CompressionCurve c;
  const std::size_t n = std::min(load_sigma.size(), load_e.size());
  std::vector<double> x;
  for (std::size_t k = 0; k < n; ++k) x.push_back(std::log10(load_sigma[k]));
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double kappa = -polyline_curvature(x, load_e, k);
    if (kappa > c.curvature && kappa > kMinCurvature) {
      c.curvature = kappa;
      c.yield_point = static_cast<int>(k);
    }
  }
  if (c.yield_point >= 0) {
    c.yield_stress = load_sigma[c.yield_point];
    const std::size_t from = static_cast<std::size_t>(c.yield_point);
    c.cc = slope_fit(load_sigma.subspan(from, n - from), load_e.subspan(from, n - from));
  }
  if (n > 0 && !unload_sigma.empty()) {
    std::vector<double> s{load_sigma[n - 1]}, e{load_e[n - 1]};
    for (std::size_t k = 0; k < std::min(unload_sigma.size(), unload_e.size()); ++k) {
      s.push_back(unload_sigma[k]);
      e.push_back(unload_e[k]);
    }
    c.cs = slope_fit(s, e);  // e rises as sigma falls: C_s > 0 as C_c
    if (c.cs.ok) std::swap(c.cs.from, c.cs.to);
  }
  return c;
}

}  // namespace breccia
