// Small scenes shared by tests: built with the public building functions only.
#pragma once
#include <cmath>
#include <vector>

#include "geom/generate.hpp"
#include "geom/rng.hpp"
#include "step/build.hpp"

namespace breccia::test {

inline std::vector<Vec2> square(Vec2 c, double s) {
  const double h = 0.5 * s;
  return {{c.x - h, c.y - h}, {c.x + h, c.y - h}, {c.x + h, c.y + h}, {c.x - h, c.y + h}};
}

/// n random angular polygons on a grid inside a box of walls, under gravity.
inline World pile(int n, std::uint64_t seed, double d = 0.1) {
  World w;
  const auto mat = add_material(w, Material{});
  Rng rng{seed, 0};
  const int cols = static_cast<int>(std::ceil(std::sqrt(n)));
  const double pitch = 1.25 * d;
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

}  // namespace breccia::test
