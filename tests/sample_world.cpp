#include "sample_world.hpp"

#include "geom/generate.hpp"
#include "step/build.hpp"

namespace breccia {

World make_sample_world(const SampleWorldSpec& spec) {
  World w;
  w.config.dt = spec.dt;
  w.config.gravity = {0.0, -9.81};
  w.config.damp_t = 0.5;
  w.config.damp_r = 0.5;
  Material m;
  m.kn = 1.0e6;
  m.ks = 5.0e5;
  m.mu = 0.5;
  const std::int32_t mat = add_material(w, m);
  add_box_walls(w, 0.0, 0.0, 0.42, 1.2, mat);
  for (auto& q : w.walls) q.mu = 0.3;  // frictional walls: wall shear history too
  w.rng.seed = spec.seed;
  Rng shapes{spec.seed, 0};
  for (int k = 0; k < spec.polygons; ++k) {
    const int col = k % 6, row = k / 6;
    const double d = 0.04 + 0.01 * shapes.uniform();
    auto poly = random_angular_polygon(shapes, 4, 7, d);
    const Vec2 c{0.04 + 0.067 * col + 0.01 * shapes.uniform(), 0.30 + 0.07 * row};
    for (Vec2& p : poly) p = p + c;
    add_polygon_body(w, poly, mat);
  }
  // Two halves of a 0.08 m square sharing the vertical edge x = xm, dropped
  // from above the pile so that they land on it.
  const double y0 = 0.30 + 0.07 * ((spec.polygons + 5) / 6) + 0.05;
  auto pair = [&](double xm, std::int32_t strength) {
    const std::vector<Vec2> left = {{xm - 0.04, y0}, {xm, y0}, {xm, y0 + 0.08}, {xm - 0.04, y0 + 0.08}};
    const std::vector<Vec2> right = {{xm, y0}, {xm + 0.04, y0}, {xm + 0.04, y0 + 0.08}, {xm, y0 + 0.08}};
    const std::int32_t a = add_polygon_body(w, left, mat);
    const std::int32_t b = add_polygon_body(w, right, mat, a);
    add_bond(w, a, b, {xm, y0}, {xm, y0 + 0.08}, 2.0 * m.kn, 2.0 * m.ks, strength);
  };
  if (spec.bonded_pair) {
    BondStrength s;
    s.sigma_t = spec.bond_sigma_t;
    s.sigma_c = 1.0e6;
    s.cohesion = 1.0e3;
    s.mu_b = 0.5;
    pair(0.12, add_bond_strength(w, s));
  }
  if (spec.strong_pair) pair(0.30, add_bond_strength(w, BondStrength{}));
  return w;
}

}  // namespace breccia
