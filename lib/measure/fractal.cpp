#include "measure/fractal.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "measure/weibull.hpp"

namespace breccia {

FractalFit fractal_dimension(std::span<const double> diameters) {
  std::vector<double> d;
  for (const double x : diameters)
    if (x > 0.0 && std::isfinite(x)) d.push_back(x);
  std::sort(d.begin(), d.end(), std::greater<>());
  // One point per distinct size, at its last rank: N(>= d) counts the ties.
  std::vector<double> lx, ly;
  for (std::size_t k = 0; k < d.size(); ++k)
    if (k + 1 == d.size() || d[k + 1] != d[k]) {
      lx.push_back(std::log(d[k]));
      ly.push_back(std::log(static_cast<double>(k + 1)));
    }
  FractalFit f;
  f.points = static_cast<int>(lx.size());
  if (f.points < 3) return f;
  const LineFit l = fit_line(lx, ly);
  if (!l.ok) return f;
  f.ok = true;
  f.dimension = -l.slope;
  f.r2 = line_r2(lx, ly, l);
  return f;
}

}  // namespace breccia
