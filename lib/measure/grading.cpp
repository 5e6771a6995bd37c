#include "measure/grading.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace breccia {

namespace {

void check_sizes(std::span<const double> sizes) {
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    if (!(sizes[k] > 0.0) || !std::isfinite(sizes[k]))
      throw std::invalid_argument("grading: sieve sizes must be positive and finite");
    if (k > 0 && !(sizes[k] > sizes[k - 1]))
      throw std::invalid_argument("grading: sieve sizes must be strictly ascending");
  }
}

void check_pair(const GradingCurve& a, const GradingCurve& b) {
  if (a.sizes != b.sizes || a.percent_passing.size() != a.sizes.size() ||
      b.percent_passing.size() != b.sizes.size())
    throw std::invalid_argument("grading: curves must be on the same sieves");
}

/// int_{log d_cut}^{log d_max} g(x) dx for g piecewise linear in x = log10 d
/// through (log10 sizes[k], g_k) (trapezoids, exact for piecewise linear g).
double integrate_above(const std::vector<double>& sizes, const std::vector<double>& g, double d_cut) {
  if (sizes.empty() || !(d_cut >= sizes.front()) || !(d_cut <= sizes.back()))
    throw std::invalid_argument("hardin: d_cut must lie within the sieve sizes");
  const double xc = std::log10(d_cut);
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < sizes.size(); ++k) {
    double x0 = std::log10(sizes[k]), x1 = std::log10(sizes[k + 1]);
    double g0 = g[k], g1 = g[k + 1];
    if (x1 <= xc) continue;
    if (x0 < xc) {  // clip the segment at the cutoff
      g0 = g0 + (g1 - g0) * (xc - x0) / (x1 - x0);
      x0 = xc;
    }
    sum += 0.5 * (g0 + g1) * (x1 - x0);
  }
  return sum;
}

}  // namespace

std::vector<double> log_spaced_sieves(double d_min, double d_max, int count) {
  if (!(d_min > 0.0) || !(d_max > d_min) || !std::isfinite(d_max) || count < 2)
    throw std::invalid_argument("log_spaced_sieves: need d_max > d_min > 0 and count >= 2");
  std::vector<double> s(count);
  const double l0 = std::log10(d_min), l1 = std::log10(d_max);
  for (int k = 0; k < count; ++k) s[k] = std::pow(10.0, l0 + (l1 - l0) * k / (count - 1));
  s.front() = d_min;  // exact ends, free of pow/log rounding
  s.back() = d_max;
  return s;
}

GradingCurve grading_curve(std::span<const GradingItem> items, std::span<const double> sizes) {
  check_sizes(sizes);
  GradingCurve c;
  c.sizes.assign(sizes.begin(), sizes.end());
  c.percent_passing.assign(sizes.size(), 0.0);
  double total = 0.0;
  for (const GradingItem& it : items) total += it.area;
  if (!(total > 0.0)) return c;
  // Area retained on each sieve, then cumulated: one pass over the items.
  std::vector<double> finer_than(sizes.size() + 1, 0.0);
  for (const GradingItem& it : items) {
    // first sieve with size > diameter: the item passes it and all larger ones
    const std::size_t k = std::upper_bound(sizes.begin(), sizes.end(), it.diameter) - sizes.begin();
    finer_than[k] += it.area;
  }
  double acc = 0.0;
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    acc += finer_than[k];
    c.percent_passing[k] = 100.0 * acc / total;
  }
  return c;
}

double marsal_bg(const GradingCurve& before, const GradingCurve& after) {
  check_pair(before, after);
  const std::size_t s = before.sizes.size();
  if (s == 0) return 0.0;
  // Retained on the pan, on each sieve but the top, and on the top sieve.
  auto retained = [s](const GradingCurve& c, std::size_t k) {
    if (k == 0) return c.percent_passing[0];
    if (k == s) return 100.0 - c.percent_passing[s - 1];
    return c.percent_passing[k] - c.percent_passing[k - 1];
  };
  double bg = 0.0;
  for (std::size_t k = 0; k <= s; ++k) bg += std::max(0.0, retained(before, k) - retained(after, k));
  return bg;
}

double hardin_potential_breakage(const GradingCurve& curve, double d_cut) {
  std::vector<double> g(curve.sizes.size());
  for (std::size_t k = 0; k < g.size(); ++k) g[k] = 1.0 - 0.01 * curve.percent_passing.at(k);
  return integrate_above(curve.sizes, g, d_cut);
}

double hardin_total_breakage(const GradingCurve& before, const GradingCurve& after, double d_cut) {
  check_pair(before, after);
  std::vector<double> g(before.sizes.size());
  for (std::size_t k = 0; k < g.size(); ++k)
    g[k] = 0.01 * (after.percent_passing[k] - before.percent_passing[k]);
  return integrate_above(before.sizes, g, d_cut);
}

double hardin_br(const GradingCurve& before, const GradingCurve& after, double d_cut) {
  const double bp = hardin_potential_breakage(before, d_cut);
  const double bt = hardin_total_breakage(before, after, d_cut);
  return bp > 0.0 ? bt / bp : 0.0;
}

GradingCurve fractal_grading(std::span<const double> sizes, double a) {
  check_sizes(sizes);
  if (!(a > 0.0) || !std::isfinite(a) || sizes.size() < 2)
    throw std::invalid_argument("fractal grading: needs an exponent > 0 and two sieves or more");
  GradingCurve c;
  c.sizes.assign(sizes.begin(), sizes.end());
  const double lo = std::pow(sizes.front(), a), hi = std::pow(sizes.back(), a);
  for (const double d : sizes) c.percent_passing.push_back(100.0 * (std::pow(d, a) - lo) / (hi - lo));
  c.percent_passing.front() = 0.0;  // exact ends
  c.percent_passing.back() = 100.0;
  return c;
}

double einav_br(const GradingCurve& initial, const GradingCurve& current, const GradingCurve& ultimate,
                double d_cut) {
  const double potential = hardin_total_breakage(initial, ultimate, d_cut);
  return potential > 0.0 ? hardin_total_breakage(initial, current, d_cut) / potential : 0.0;
}

}  // namespace breccia
