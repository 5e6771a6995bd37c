#include "step/build.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "geom/polygon.hpp"
#include "geom/split.hpp"

namespace breccia {
namespace {

void check_finite_positive(double v, const char* what) {
  if (!std::isfinite(v) || v <= 0.0)
    throw std::invalid_argument(std::string(what) + " must be finite and > 0 (got " + std::to_string(v) + ")");
}

}  // namespace

std::int32_t add_material(World& w, const Material& m) {
  check_finite_positive(m.density, "material density (kg/m^3)");
  check_finite_positive(m.kn, "material kn (N/m)");
  check_finite_positive(m.ks, "material ks (N/m)");
  if (!std::isfinite(m.mu) || m.mu < 0.0) throw std::invalid_argument("material mu must be finite and >= 0");
  w.materials.push_back(m);
  return static_cast<std::int32_t>(w.materials.size() - 1);
}

std::int32_t add_bond_strength(World& w, const BondStrength& s) {
  check_finite_positive(s.sigma_t, "bond sigma_t (Pa)");
  check_finite_positive(s.sigma_c, "bond sigma_c (Pa)");
  if (!std::isfinite(s.cohesion) || s.cohesion < 0.0) throw std::invalid_argument("bond cohesion must be >= 0 Pa");
  if (!std::isfinite(s.mu_b) || s.mu_b < 0.0) throw std::invalid_argument("bond mu_b must be >= 0");
  w.bond_strengths.push_back(s);
  return static_cast<std::int32_t>(w.bond_strengths.size() - 1);
}

std::int32_t add_polygon_body(World& w, std::span<const Vec2> v, std::int32_t material, std::int32_t base) {
  if (material < 0 || material >= static_cast<std::int32_t>(w.materials.size()))
    throw std::invalid_argument("material id " + std::to_string(material) + " out of range [0, " +
                                std::to_string(w.materials.size()) + ")");
  const std::string err = validate_polygon(v);
  if (!err.empty()) throw std::invalid_argument("invalid polygon: " + err);
  const MassProps mp = mass_properties(v);
  std::vector<Vec2> local(v.begin(), v.end());
  for (Vec2& p : local) p = p - mp.centroid;
  const double rho = w.materials[material].density;
  const auto id = static_cast<std::int32_t>(w.bodies.size());
  w.bodies.add(local, rho * mp.area, rho * mp.polar_moment, mp.area, material, base < 0 ? id : base,
               mp.centroid, 0.0);
  invalidate_caches(w);
  return id;
}

std::int32_t add_bond(World& w, std::int32_t i, std::int32_t j, Vec2 p0, Vec2 p1, double kn, double ks,
                      std::int32_t strength) {
  const auto n = static_cast<std::int32_t>(w.bodies.size());
  if (i < 0 || j < 0 || i >= n || j >= n || i == j)
    throw std::invalid_argument("bond bodies " + std::to_string(i) + ", " + std::to_string(j) +
                                " invalid (need two distinct ids in [0, " + std::to_string(n) + "))");
  if (strength < 0 || strength >= static_cast<std::int32_t>(w.bond_strengths.size()))
    throw std::invalid_argument("bond strength id " + std::to_string(strength) + " out of range");
  check_finite_positive(kn, "bond kn (N/m)");
  check_finite_positive(ks, "bond ks (N/m)");
  if (i > j) std::swap(i, j);
  const Vec2 e = p1 - p0;
  const double lb = length(e);
  check_finite_positive(lb, "bond edge length (m)");
  const Bodies& b = w.bodies;
  const Vec2 m = 0.5 * (p0 + p1);
  const Vec2 xi{b.x[i], b.y[i]}, xj{b.x[j], b.y[j]};
  Vec2 nrm = (1.0 / lb) * Vec2{e.y, -e.x};
  if (dot(nrm, xj - xi) < 0.0) nrm = -nrm;  // from i to j
  const Rot qi{b.qc[i], b.qs[i]}, qj{b.qc[j], b.qs[j]};
  const Vec2 ai = rotate_inv(qi, m - xi), aj = rotate_inv(qj, m - xj);
  const Vec2 ni = rotate_inv(qi, nrm), nj = rotate_inv(qj, nrm);
  Bonds& d = w.bonds;
  d.i.push_back(i);
  d.j.push_back(j);
  d.base.push_back(b.base[i]);
  d.aix.push_back(ai.x);
  d.aiy.push_back(ai.y);
  d.ajx.push_back(aj.x);
  d.ajy.push_back(aj.y);
  d.nix.push_back(ni.x);
  d.niy.push_back(ni.y);
  d.njx.push_back(nj.x);
  d.njy.push_back(nj.y);
  d.length.push_back(lb);
  d.kn.push_back(kn);
  d.ks.push_back(ks);
  d.kr.push_back(kn * lb * lb / 12.0);  // Ktheta = Kn Lb^3 / 12 with kn = Kn Lb
  d.theta0.push_back(b.theta[j] - b.theta[i]);
  d.strength.push_back(strength);
  d.mode.push_back(0);
  d.fn.push_back(0.0);
  d.fs.push_back(0.0);
  d.moment.push_back(0.0);
  invalidate_caches(w);
  return static_cast<std::int32_t>(d.size() - 1);
}

std::int32_t add_base_particle(World& w, const std::vector<std::vector<Vec2>>& parts, std::int32_t material,
                               const BondSpec& spec) {
  if (parts.empty()) throw std::invalid_argument("base particle has no parts");
  if (spec.strength < 0 || spec.strength >= static_cast<std::int32_t>(w.bond_strengths.size()))
    throw std::invalid_argument("bond strength id " + std::to_string(spec.strength) + " out of range");
  check_finite_positive(spec.lambda, "bond stiffness ratio lambda");
  if (material < 0 || material >= static_cast<std::int32_t>(w.materials.size()))
    throw std::invalid_argument("material id out of range");
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const std::string err = validate_polygon(parts[k]);
    if (!err.empty()) throw std::invalid_argument("part " + std::to_string(k) + ": " + err);
  }
  double area = 0.0;
  for (const auto& p : parts) area += mass_properties(p).area;
  const double size = equivalent_diameter(area);
  const auto first = static_cast<std::int32_t>(w.bodies.size());
  for (const auto& p : parts) add_polygon_body(w, p, material, first);
  if (!(spec.width > 0.0 && spec.width <= 1.0)) throw std::invalid_argument("bond width fraction must be in (0, 1]");
  double kb = spec.lambda * w.materials[material].kn;
  double ksb = spec.lambda * w.materials[material].ks;
  if (spec.width != 1.0) {
    kb *= spec.width;
    ksb *= spec.width;
  }
  // Above kSplitGrainScaledPieces parts the threshold follows the mean part's
  // size, as the split's floors do (geom/split.hpp): a fixed fraction of the
  // grain would leave a growing share of short interior edges unbonded
  // (4.5 % of the shared length at 32 parts, against 0.1 % at 4).
  const auto n_parts = static_cast<double>(parts.size());
  const double min_edge = parts.size() <= static_cast<std::size_t>(kSplitGrainScaledPieces)
                              ? spec.min_edge_fraction * size
                              : spec.min_edge_fraction * size * std::sqrt(kSplitGrainScaledPieces / n_parts);
  for (const SharedEdge& e : shared_edges(parts, min_edge)) {
    if (spec.width == 1.0) {
      add_bond(w, first + e.a, first + e.b, e.p0, e.p1, kb, ksb, spec.strength);
      continue;
    }
    // The bond spans the middle `width` of the edge: same midpoint and normal.
    const Vec2 m = 0.5 * (e.p0 + e.p1), h = (0.5 * spec.width) * (e.p1 - e.p0);
    add_bond(w, first + e.a, first + e.b, m - h, m + h, kb, ksb, spec.strength);
  }
  return first;
}

void add_box_walls(World& w, double x0, double y0, double x1, double y1, std::int32_t material) {
  if (!(x1 > x0) || !(y1 > y0) || !std::isfinite(x0 + x1 + y0 + y1))
    throw std::invalid_argument("wall box must have x1 > x0 and y1 > y0, finite (m)");
  if (material < 0 || material >= static_cast<std::int32_t>(w.materials.size()))
    throw std::invalid_argument("wall material id out of range");
  const auto first = static_cast<std::int32_t>(w.walls.size());
  auto wall = [&](Vec2 n, double off, std::int32_t a, std::int32_t b) {
    Wall q;
    q.normal = n;
    q.offset = off;
    q.material = material;
    q.span_a = first + a;
    q.span_b = first + b;
    w.walls.push_back(q);
  };
  wall({0.0, 1.0}, y0, 1, 3);    // bottom: dot(p, n) <= y0 is solid
  wall({-1.0, 0.0}, -x1, 0, 2);  // right
  wall({0.0, -1.0}, -y1, 1, 3);  // top
  wall({1.0, 0.0}, x0, 0, 2);    // left
}

}  // namespace breccia
