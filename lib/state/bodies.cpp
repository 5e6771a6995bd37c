#include "state/bodies.hpp"

#include <cmath>

#include "geom/polygon.hpp"
#include "geom/trig.hpp"
#include "state/parallel.hpp"

namespace breccia {

std::int32_t Bodies::add(std::span<const Vec2> lv, double m, double inertia_kgm2, double area_m2,
                         std::int32_t material_id, std::int32_t base_id, Vec2 p, double angle) {
  const auto id = static_cast<std::int32_t>(size());
  x.push_back(p.x);
  y.push_back(p.y);
  // Set-up only: the step itself never evaluates trigonometry.
  qc.push_back(det_cos(angle));
  qs.push_back(det_sin(angle));
  theta.push_back(angle);
  vx.push_back(0.0);
  vy.push_back(0.0);
  w.push_back(0.0);
  fx.push_back(0.0);
  fy.push_back(0.0);
  tq.push_back(0.0);
  ex.push_back(0.0);
  ey.push_back(0.0);
  et.push_back(0.0);
  mass.push_back(m);
  inv_mass.push_back(m > 0.0 ? 1.0 / m : 0.0);
  inertia.push_back(inertia_kgm2);
  inv_inertia.push_back(inertia_kgm2 > 0.0 ? 1.0 / inertia_kgm2 : 0.0);
  area.push_back(area_m2);
  radius.push_back(bounding_radius(lv, Vec2{0.0, 0.0}));
  material.push_back(material_id);
  base.push_back(base_id);
  vbegin.push_back(static_cast<std::int32_t>(local.size()));
  vcount.push_back(static_cast<std::int32_t>(lv.size()));
  for (const Vec2 v : lv) local.push_back(v);
  world.resize(local.size());
  return id;
}

void Bodies::transform_vertices(int threads) {
  const auto n = static_cast<std::int64_t>(size());
  parallel_for(n, threads, kParallelTransform, [&](std::int64_t i) {
    const Rot q{qc[i], qs[i]};
    const Vec2 c{x[i], y[i]};
    const std::int32_t b = vbegin[i], e = b + vcount[i];
    for (std::int32_t k = b; k < e; ++k) world[k] = c + rotate(q, local[k]);
  });
}

}  // namespace breccia
