// Small scenes shared by tests: built with the public building functions only.
#pragma once
#include <cmath>
#include <vector>

#include "geom/generate.hpp"
#include "geom/polygon.hpp"
#include "geom/rng.hpp"
#include "geom/trig.hpp"
#include "step/build.hpp"

namespace breccia::test {

inline std::vector<Vec2> square(Vec2 c, double s) {
  const double h = 0.5 * s;
  return {{c.x - h, c.y - h}, {c.x + h, c.y - h}, {c.x + h, c.y + h}, {c.x - h, c.y + h}};
}

/// A body set up directly in the arrays the narrow-phase kernels read (no
/// mass, no material): centroid, bounding radius, local and world vertices of
/// the polygon `world`. For the kernel tests and benchmarks.
inline void add_kernel_body(Bodies& b, const std::vector<Vec2>& world) {
  const MassProps mp = mass_properties(world);
  std::vector<Vec2> local;
  for (const Vec2 v : world) local.push_back(v - mp.centroid);
  b.x.push_back(mp.centroid.x);
  b.y.push_back(mp.centroid.y);
  b.radius.push_back(bounding_radius(local, Vec2{0.0, 0.0}));
  b.vbegin.push_back(static_cast<std::int32_t>(b.world.size()));
  b.vcount.push_back(static_cast<std::int32_t>(world.size()));
  for (const Vec2 v : world) {
    b.world.push_back(v);
    b.local.push_back(v - mp.centroid);
  }
}

/// Two random angular polygons (vmin..vmax vertices, diameters uniform in
/// [size_lo, size_hi], m), A about `at` and B's centre in a random direction
/// from A's at (near_lo .. near_hi) x (r_A + r_B): with near < 1 the bounding
/// circles overlap. The kernel tests' and benchmarks' pairs.
struct PolygonPair {
  std::vector<Vec2> a, b;
};
inline PolygonPair random_pair(Rng& rng, int vmin, int vmax, double size_lo, double size_hi, double near_lo,
                               double near_hi, Vec2 at) {
  PolygonPair p;
  p.a = random_angular_polygon(rng, vmin, vmax, rng.uniform(size_lo, size_hi));
  p.b = random_angular_polygon(rng, vmin, vmax, rng.uniform(size_lo, size_hi));
  const double ra = bounding_radius(p.a, {0.0, 0.0}), rb = bounding_radius(p.b, {0.0, 0.0});
  const double ang = rng.uniform(0.0, 2.0 * trig_detail::kPiHi);
  const double d = (ra + rb) * rng.uniform(near_lo, near_hi);
  const Vec2 cb = at + Vec2{d * det_cos(ang), d * det_sin(ang)};
  for (Vec2& v : p.a) v = v + at;
  for (Vec2& v : p.b) v = v + cb;
  return p;
}

/// n random angular polygons on a grid of pitch `pitch` d inside a box of
/// walls, under gravity (at pitch 1.25 none touches at first; at 1.0 the
/// larger ones overlap their neighbours slightly).
inline World pile(int n, std::uint64_t seed, double d = 0.1, double pitch_d = 1.25) {
  World w;
  const auto mat = add_material(w, Material{});
  Rng rng{seed, 0};
  const int cols = static_cast<int>(std::ceil(std::sqrt(n)));
  const double pitch = pitch_d * d;
  for (int k = 0; k < n; ++k) {
    auto p = random_angular_polygon(rng, 5, 8, d * rng.uniform(0.7, 1.0));
    const Vec2 c{pitch * (k % cols + 0.5), pitch * (k / cols + 0.5)};
    for (Vec2& v : p) v = v + c;
    add_polygon_body(w, p, mat);
  }
  add_box_walls(w, 0.0, 0.0, pitch * cols, pitch * (n / cols + 2), mat);
  w.config.dt = 2e-5;
  w.config.gravity = {0.0, -9.81};
  w.config.damp_t = 5.0;
  w.config.damp_r = 5.0;
  return w;
}

/// cols x rows base particles, each a square of side 2 s cut into 2 x 2
/// bonded sub-squares (4 bonds, kn = ks = 4e7 N/m, the strength given), each
/// base turned by a small random angle, on a pitch 2 s - overlap so that
/// neighbours touch from the first step; box walls, gravity, dt 1e-5 s (well
/// under the critical step of these 6 kg squares). Bodies 4 cols rows, bonds
/// the same.
inline World bonded_grid(int cols, int rows, const BondStrength& strength, std::uint64_t seed = 1,
                         double s = 0.05, double overlap = 1e-3) {
  World w;
  const auto mat = add_material(w, Material{});
  const auto st = add_bond_strength(w, strength);
  Rng rng{seed, 0};
  const double pitch = 2.0 * s - overlap;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const Vec2 centre{pitch * (c + 0.5) + overlap, pitch * (r + 0.5) + overlap};
      const double a = rng.uniform(-0.02, 0.02);
      const Rot q{det_cos(a), det_sin(a)};  // the deterministic trig: the same scene on every machine
      auto at = [&](double x, double y) { return centre + rotate(q, Vec2{x, y}); };
      const auto first = static_cast<std::int32_t>(w.bodies.size());
      for (int k = 0; k < 4; ++k) {
        const double x0 = (k % 2 - 1) * s, y0 = (k / 2 - 1) * s;
        const std::vector<Vec2> p{at(x0, y0), at(x0 + s, y0), at(x0 + s, y0 + s), at(x0, y0 + s)};
        add_polygon_body(w, p, mat, first);
      }
      // Shared edges: 0|1 and 2|3 along x = 0, 0|2 and 1|3 along y = 0.
      add_bond(w, first, first + 1, at(0.0, -s), at(0.0, 0.0), 4e7, 4e7, st);
      add_bond(w, first + 2, first + 3, at(0.0, 0.0), at(0.0, s), 4e7, 4e7, st);
      add_bond(w, first, first + 2, at(-s, 0.0), at(0.0, 0.0), 4e7, 4e7, st);
      add_bond(w, first + 1, first + 3, at(0.0, 0.0), at(s, 0.0), 4e7, 4e7, st);
    }
  add_box_walls(w, 0.0, 0.0, pitch * cols + 2.0 * overlap, pitch * (rows + 1), mat);
  w.config.dt = 1e-5;
  w.config.gravity = {0.0, -9.81};
  return w;
}

}  // namespace breccia::test
