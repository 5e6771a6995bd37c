#include "geom/generate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "geom/polygon.hpp"
#include "geom/trig.hpp"

namespace breccia {
namespace {

constexpr double kJitter = 0.35;           // of the angular step 2 pi/n
constexpr double kMinEdgeOfDiameter = 0.15;
constexpr int kMaxAttempts = 10000;        // a 16-gon needs 2 on average, n <= 8 one

}  // namespace

std::vector<Vec2> random_angular_polygon(Rng& rng, int min_vertices, int max_vertices,
                                         double equivalent_diameter) {
  if (min_vertices < kMinVertices || max_vertices > kMaxVertices || min_vertices > max_vertices)
    throw std::invalid_argument("random_angular_polygon: vertex counts must satisfy 3 <= min <= max <= 16");
  if (!(equivalent_diameter > 0.0) || !std::isfinite(equivalent_diameter))
    throw std::invalid_argument("random_angular_polygon: diameter must be positive and finite");
  const int n = min_vertices + static_cast<int>(rng.below(static_cast<std::uint32_t>(max_vertices - min_vertices + 1)));
  const double two_pi = 2.0 * trig_detail::kPiHi;
  const double step = two_pi / n;
  const double target_area = 0.25 * trig_detail::kPiHi * equivalent_diameter * equivalent_diameter;
  // Many sides make 0.15 d unreachable (a regular 16-gon's edge is 0.198 d),
  // so the limit is also capped at half the regular polygon's edge.
  const double regular_edge_of_d =
      trig_detail::kPiHi * det_sin(trig_detail::kPiHi / n) / std::sqrt(0.5 * trig_detail::kPiHi * n * det_sin(step));
  const double min_edge = std::min(kMinEdgeOfDiameter, 0.5 * regular_edge_of_d) * equivalent_diameter;

  std::vector<Vec2> v(static_cast<std::size_t>(n));
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    const double phase = rng.uniform(0.0, two_pi);
    for (int k = 0; k < n; ++k) {
      const double a = phase + step * (k + rng.uniform(-kJitter, kJitter));
      v[static_cast<std::size_t>(k)] = {det_cos(a), det_sin(a)};
    }
    // Centre on the centroid, then scale to the requested area.
    const MassProps mp = mass_properties(v);
    if (!(mp.area > 0.0)) continue;
    const double s = std::sqrt(target_area / mp.area);
    for (Vec2& p : v) p = s * (p - mp.centroid);
    if (!validate_polygon(v).empty()) continue;
    bool short_edge = false;
    for (int k = 0; k < n; ++k)
      if (length(v[static_cast<std::size_t>((k + 1) % n)] - v[static_cast<std::size_t>(k)]) < min_edge) short_edge = true;
    if (short_edge) continue;
    return v;
  }
  // Unreachable in practice (the acceptance rate is above 50 % for every n).
  throw std::runtime_error("random_angular_polygon: no acceptable polygon after " +
                           std::to_string(kMaxAttempts) + " draws");
}

double sample_diameter(Rng& rng, const Gradation& g) {
  if (!(g.d_min > 0.0) || !(g.d_max >= g.d_min) || !std::isfinite(g.d_max))
    throw std::invalid_argument("sample_diameter: need 0 < d_min <= d_max < inf");
  const double u = rng.uniform();
  if (!g.log_uniform) return g.d_min + (g.d_max - g.d_min) * u;
  // d = d_min (d_max/d_min)^u; clamp so rounding never leaves [d_min, d_max].
  const double d = g.d_min * det_exp(u * det_log(g.d_max / g.d_min));
  return std::clamp(d, g.d_min, g.d_max);
}

}  // namespace breccia
