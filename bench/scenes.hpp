// Scenes shared by the benchmarks and the peer comparison (docs/performance.md).
// Built with the public building functions only, deterministic for a seed.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "geom/generate.hpp"
#include "geom/polygon.hpp"
#include "geom/rng.hpp"
#include "protocol/assembly.hpp"
#include "protocol/biaxial.hpp"
#include "protocol/spec.hpp"
#include "step/build.hpp"
#include "step/world.hpp"

namespace breccia::bench {

/// The polygons of the peer scene (docs/performance.md): n convex polygons,
/// 5..8 vertices, equivalent diameter uniform in [0.8, 1.6] x scale, about the
/// origin. The Box2D program in bench/peers/ reads the same list.
inline std::vector<std::vector<Vec2>> peer_polygons(int n, double scale, std::uint64_t seed = 7) {
  Rng rng{seed, 0};
  std::vector<std::vector<Vec2>> out;
  out.reserve(n);
  for (int k = 0; k < n; ++k) {
    const double d = scale * rng.uniform(0.8, 1.6);
    out.push_back(random_angular_polygon(rng, 5, 8, d));
  }
  return out;
}

struct PeerLayout {
  std::vector<Vec2> centre;  ///< grid position of each polygon
  double width = 0.0;        ///< box width = sqrt(total area / 0.8)
  double height = 0.0;       ///< box height (tall enough for the grid)
};

/// A square grid without overlap inside a box of width sqrt(total area / 0.8).
inline PeerLayout peer_layout(const std::vector<std::vector<Vec2>>& polys, double scale) {
  PeerLayout L;
  double area = 0.0, rmax = 0.0;
  for (const auto& p : polys) {
    area += signed_area(p);
    rmax = std::max(rmax, bounding_radius(p, Vec2{0.0, 0.0}));
  }
  L.width = std::sqrt(area / 0.8);
  const double pitch = 2.0 * rmax * 1.02;
  const int cols = std::max(1, static_cast<int>(std::floor(L.width / pitch)));
  const double gap = L.width / cols;
  const int n = static_cast<int>(polys.size());
  for (int k = 0; k < n; ++k) L.centre.push_back({gap * (k % cols + 0.5), gap * (k / cols + 0.5)});
  L.height = gap * (n / cols + 2);
  (void)scale;
  return L;
}

/// The peer scene in breccia: polygons of 0.8..1.6 m (the scale of the
/// Box2D run), density 2500, friction 0.5 (walls too), gravity; kn = ks =
/// 2e8 N/m so that the deepest overlap of the settled pile stays below about
/// 0.5 % of a diameter; dt half the critical step; light damping so that it
/// settles. Not yet settled.
inline World peer_world(int n = 1500, std::uint64_t seed = 7, double scale = 1.0) {
  World w;
  Material m;
  m.density = 2500.0;
  m.mu = 0.5;
  m.kn = m.ks = 2.0e8;
  const auto mat = add_material(w, m);
  const auto polys = peer_polygons(n, scale, seed);
  const PeerLayout L = peer_layout(polys, scale);
  for (int k = 0; k < n; ++k) {
    std::vector<Vec2> p = polys[k];
    for (Vec2& v : p) v = v + L.centre[k];
    add_polygon_body(w, p, mat);
  }
  add_box_walls(w, 0.0, 0.0, L.width, L.height, mat);
  for (auto& wl : w.walls) wl.mu = 0.5;
  w.config.dt = 6.0e-4 * scale;
  w.config.gravity = {0.0, -9.81};
  w.config.damp_t = 2.0;
  w.config.damp_r = 2.0;
  return w;
}

/// peer_world settled into a dense pile: 7500 steps at 4 g with damping 1/s
/// (the pile forms in ~5 simulated seconds instead of ~20), then 4500 steps
/// at g with damping 5/s. About 2700 touching contacts for n = 1500
/// (Box2D's pile: 2900 with its speculative margin).
inline World settled_peer_world(int n = 1500, std::uint64_t seed = 7, int threads = 1) {
  World w = peer_world(n, seed);
  w.config.threads = threads;
  w.config.gravity = {0.0, -4.0 * 9.81};
  w.config.damp_t = w.config.damp_r = 1.0;
  step_world(w, 7500);
  w.config.gravity = {0.0, -9.81};
  w.config.damp_t = w.config.damp_r = 5.0;
  step_world(w, 4500);
  w.config.threads = 1;
  return w;
}

/// A dense packing generated directly (no settling), for the scaling runs up
/// to 1e6 bodies: n polygons (5..8 vertices) on a triangular lattice of pitch
/// d, each scaled so that its bounding radius is (1 + overlap) d / 2, so that
/// neighbours overlap slightly (by at most overlap x d) as after compaction,
/// inside a box of four walls at the lattice's edge; no gravity, heavy
/// damping. About 1.8 overlapping contacts per body (the settled pile: 1.8),
/// deepest overlap ~6 % of a diameter.
inline World lattice_world(int n, std::uint64_t seed = 3, double d = 0.01, double overlap = 0.12) {
  World w;
  const auto mat = add_material(w, Material{});
  Rng rng{seed, 0};
  const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = (n + cols - 1) / cols;
  const double row = d * 0.8660254037844386;
  for (int k = 0; k < n; ++k) {
    auto p = random_angular_polygon(rng, 5, 8, d);
    const double s = 0.5 * d * (1.0 + overlap) / bounding_radius(p, Vec2{0.0, 0.0});
    const Vec2 c{d * (k % cols + 0.5 * ((k / cols) & 1)), row * (k / cols)};
    for (Vec2& v : p) v = c + s * v;
    add_polygon_body(w, p, mat);
  }
  add_box_walls(w, -0.5 * d, -0.5 * d, d * (cols + 0.5), row * (rows - 1) + 0.5 * d, mat);
  w.config.dt = 1.0e-5;
  w.config.damp_t = 200.0;
  w.config.damp_r = 200.0;
  return w;
}

/// The paper's series-B assembly (bonded sub-particles) with `base` grains,
/// compacted for `steps` steps at sigma3 (walls box boundary).
inline BiaxialTest bonded_test(int base = 500, double sigma3 = 1.0e6, int threads = 1) {
  BiaxialSpec s = paper_spec('B', sigma3);
  s.generation.count = base;
  s.step.threads = threads;
  return BiaxialTest(s);
}

}  // namespace breccia::bench
