#include "protocol/assembly.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "geom/generate.hpp"
#include "geom/polygon.hpp"
#include "geom/split.hpp"
#include "geom/trig.hpp"
#include "step/build.hpp"
#include "step/critical_dt.hpp"
#include "step/weibull_strength.hpp"

namespace breccia {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

// Hexagonal lattice points nearest the origin: a round patch for the circle.
std::vector<Vec2> circle_sites(int n, double pitch) {
  std::vector<Vec2> pts;
  const int m = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)))) + 2;
  const double h = pitch * std::sqrt(3.0) / 2.0;
  for (int r = -m; r <= m; ++r)
    for (int c = -m; c <= m; ++c) pts.push_back({pitch * (c + 0.5 * (r & 1)), h * r});
  // Nearest first; ties by angle-free keys (y then x) so the order is exact.
  std::sort(pts.begin(), pts.end(), [](Vec2 a, Vec2 b) {
    const double da = dot(a, a), db = dot(b, b);
    if (da != db) return da < db;
    if (a.y != b.y) return a.y < b.y;
    return a.x < b.x;
  });
  pts.resize(n);
  return pts;
}

std::vector<Vec2> box_sites(int n, double pitch) {
  std::vector<Vec2> pts;
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  for (int k = 0; k < n; ++k) pts.push_back({pitch * (k % cols + 0.5), pitch * (k / cols + 0.5)});
  return pts;
}

}  // namespace

void validate_spec(const BiaxialSpec& s) {
  const auto& g = s.generation;
  require(g.count >= 1 && g.count <= 2000000, "generation.count must be in [1, 2000000]");
  require(g.min_vertices >= 3 && g.max_vertices <= 16 && g.min_vertices <= g.max_vertices,
          "generation.vertices must satisfy 3 <= min <= max <= 16");
  require(std::isfinite(g.d_min) && g.d_min > 0.0 && std::isfinite(g.d_max) && g.d_max >= g.d_min,
          "generation.diameter must satisfy 0 < d_min <= d_max (m)");
  const std::string physics = physics_error(s.step), run = run_options_error(s.step);
  require(physics.empty(), "simulation." + physics);
  require(run.empty(), "simulation." + run);
  require(s.compaction.sigma3 > 0.0 && std::isfinite(s.compaction.sigma3), "sigma3 must be > 0 (Pa)");
  require(s.compaction.tolerance > 0.0 && s.compaction.tolerance < 1.0, "compaction.tolerance must be in (0, 1)");
  require(s.compaction.max_steps >= s.compaction.min_steps && s.compaction.min_steps >= 0,
          "compaction.max_steps must be >= min_steps >= 0");
  require(s.shear.strain_rate > 0.0 && s.shear.strain_rate < 10.0, "shear.strain_rate must be in (0, 10) 1/s");
  require(s.shear.final_strain > 0.0 && s.shear.final_strain < 0.6, "shear.final_strain must be in (0, 0.6)");
  const auto& b = s.breakage;
  if (b.enabled) {
    require(b.k_min >= 1 && b.k_max <= kSplitMaxPieces && b.k_min <= b.k_max,
            "breakage.subparticles must be in [1, " + std::to_string(kSplitMaxPieces) + "]");
    require(b.lambda > 0.0 && std::isfinite(b.lambda), "breakage.lambda must be > 0");
    require(b.width > 0.0 && b.width <= 1.0, "breakage.bond_width must be in (0, 1]");
  }
  const std::string law = weibull_error(b.weibull);
  require(law.empty(), "breakage." + law);
  require(!b.weibull.on() || b.enabled, "breakage.weibull_modulus needs breakage (bonded grains)");
  require(s.dt_critical_fraction == 0.0 ||
              (s.dt_critical_fraction >= kDtCriticalFractionMin && s.dt_critical_fraction <= 1.0),
          "dt_critical_fraction must be 0 (dt as given) or in [0.001, 1]");
  require(s.boundary.servo_alpha > 0.0 && s.boundary.servo_alpha <= 1.0, "boundary.servo_alpha must be in (0, 1]");
  require(s.boundary.max_wall_speed > 0.0, "boundary.max_wall_speed must be > 0 (m/s)");
  require(s.boundary.servo_integral >= 0.0 && std::isfinite(s.boundary.servo_integral),
          "boundary.servo_integral must be finite and >= 0 (1/s)");
}

World build_assembly(const BiaxialSpec& s) {
  validate_spec(s);
  World w;
  w.config = s.step;
  const std::int32_t mat = add_material(w, s.material);
  const std::int32_t strength = add_bond_strength(w, s.breakage.strength);
  Rng rng{s.generation.seed, 0};
  const auto& g = s.generation;
  // Shapes first, so the lattice pitch fits the largest one.
  std::vector<std::vector<Vec2>> shapes(g.count);
  double rmax = 0.0;
  const Gradation grad{g.d_min, g.d_max, g.log_uniform};
  for (auto& p : shapes) {
    p = random_angular_polygon(rng, g.min_vertices, g.max_vertices, sample_diameter(rng, grad));
    const double a = rng.uniform(0.0, 2.0 * std::numbers::pi);
    const Rot q{det_cos(a), det_sin(a)};
    for (Vec2& v : p) v = rotate(q, v);
    rmax = std::max(rmax, bounding_radius(p, Vec2{0.0, 0.0}));
  }
  const double pitch = 2.0 * rmax * 1.02;
  const auto sites = g.region == Region::circle ? circle_sites(g.count, pitch) : box_sites(g.count, pitch);
  BondSpec bs;
  bs.strength = strength;
  bs.lambda = s.breakage.lambda;
  bs.min_edge_fraction = s.breakage.min_edge_fraction;
  bs.width = s.breakage.width;
  for (int k = 0; k < g.count; ++k) {
    std::vector<Vec2> p = shapes[k];
    for (Vec2& v : p) v = v + sites[k];
    if (!s.breakage.enabled) {
      add_polygon_body(w, p, mat);
      continue;
    }
    const int parts = s.breakage.k_min + static_cast<int>(rng.below(s.breakage.k_max - s.breakage.k_min + 1));
    std::vector<std::vector<Vec2>> tiles =
        parts <= 1 ? std::vector<std::vector<Vec2>>{p}
        : s.breakage.method == SplitMethod::voronoi ? split_voronoi(p, parts, rng)
                                                    : split_chords(p, parts, rng);
    const std::string err = check_tiling(p, tiles);
    if (!err.empty()) tiles = {p};  // a failed split keeps the grain whole (counted in docs)
    add_base_particle(w, tiles, mat, bs);
  }
  // The strength law, then the time step: both from the assembly as built.
  if (s.breakage.enabled && s.breakage.weibull.on())
    apply_weibull_strengths(w, base_diameters(w), s.breakage.weibull, weibull_stream(s.generation.seed));
  if (s.dt_critical_fraction > 0.0) w.config.dt = derived_time_step(w, s.dt_critical_fraction);
  if (s.boundary.kind == BoundaryKind::walls) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Vec2 v : sites) {
      x0 = std::min(x0, v.x - pitch);
      x1 = std::max(x1, v.x + pitch);
      y0 = std::min(y0, v.y - pitch);
      y1 = std::max(y1, v.y + pitch);
    }
    add_box_walls(w, x0, y0, x1, y1, mat);
    for (Wall& q : w.walls) apply_wall_settings(q, s.boundary);
  }
  return w;
}

BiaxialSpec with_derived_time_step(BiaxialSpec s) {
  if (s.dt_critical_fraction > 0.0) s.step.dt = build_assembly(s).config.dt;
  return s;
}

void apply_wall_settings(Wall& q, const BoundarySpec& b) {
  q.mu = b.wall_friction;
  q.servo_alpha = b.servo_alpha;
  q.servo_integral = b.servo_integral;
  q.max_speed = b.max_wall_speed;
}

}  // namespace breccia
