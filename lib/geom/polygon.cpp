#include "geom/polygon.hpp"

#include <cmath>
#include <numbers>

namespace breccia {

double signed_area(std::span<const Vec2> v) {
  double a = 0.0;
  const std::size_t n = v.size();
  for (std::size_t k = 0; k < n; ++k) a += cross(v[k], v[(k + 1) % n]);
  return 0.5 * a;
}

std::string validate_polygon(std::span<const Vec2> v) {
  const int n = static_cast<int>(v.size());
  if (n < kMinVertices || n > kMaxVertices)
    return "polygon has " + std::to_string(n) + " vertices; allowed 3 to 16";
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(v[k].x) || !std::isfinite(v[k].y))
      return "vertex " + std::to_string(k) + " is not finite";
  // The tests below multiply lengths (the mass properties, fourth powers):
  // coordinates beyond 1e15 m would overflow them and be misreported.
  for (int k = 0; k < n; ++k)
    if (std::fabs(v[k].x) > kMaxCoordinate || std::fabs(v[k].y) > kMaxCoordinate)
      return "vertex " + std::to_string(k) + " is out of range (|coordinate| > 1e15 m)";
  double scale = 0.0;
  for (int k = 0; k < n; ++k) scale = std::fmax(scale, length(v[k] - v[0]));
  if (!(scale > 0.0)) return "polygon has zero extent";
  // Repeats first: a repeated vertex would otherwise be reported as collinear
  // by the turn test of the edge before it.
  for (int k = 0; k < n; ++k)
    if (length(v[(k + 1) % n] - v[k]) <= 1e-12 * scale)
      return "vertices " + std::to_string(k) + " and " + std::to_string((k + 1) % n) + " repeat";
  for (int k = 0; k < n; ++k) {
    const Vec2 a = v[k], b = v[(k + 1) % n], c = v[(k + 2) % n];
    const double turn = cross(b - a, c - b);
    // Relative test so that the answer does not depend on the polygon's size.
    const double tol = 1e-12 * length(b - a) * length(c - b);
    if (std::fabs(turn) <= tol)
      return "vertex " + std::to_string((k + 1) % n) + " is collinear with its neighbours";
    if (turn < 0.0 && signed_area(v) < 0.0)
      return "polygon is clockwise; vertices must run counter-clockwise";
    if (turn < 0.0)
      return "polygon is not convex and counter-clockwise at vertex " + std::to_string((k + 1) % n);
  }
  // Every turn positive is not enough: a star polygon winds more than once.
  double winding = 0.0;
  for (int k = 0; k < n; ++k) {
    const Vec2 a = v[(k + 1) % n] - v[k], b = v[(k + 2) % n] - v[(k + 1) % n];
    winding += std::atan2(cross(a, b), dot(a, b));
  }
  if (winding > 2.0 * std::numbers::pi * 1.5) return "polygon winds more than once (self-intersecting)";
  if (!(signed_area(v) > 0.0)) return "polygon area is not positive";
  return {};
}

ShoelaceSums shoelace_sums(std::span<const Vec2> v) {
  ShoelaceSums s;
  const std::size_t n = v.size();
  if (n == 0) return s;
  s.origin = v[0];
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 p = v[k] - s.origin, q = v[(k + 1) % n] - s.origin;
    const double w = cross(p, q);
    s.a2 += w;
    s.cx += (p.x + q.x) * w;
    s.cy += (p.y + q.y) * w;
    s.ixx += (p.x * p.x + p.x * q.x + q.x * q.x) * w;
    s.iyy += (p.y * p.y + p.y * q.y + q.y * q.y) * w;
    // Not ixx + iyy: summed in this order since the first release (the bits of
    // every body's inertia).
    s.polar += (dot(p, p) + dot(p, q) + dot(q, q)) * w;
  }
  return s;
}

MassProps mass_properties(std::span<const Vec2> v) {
  const ShoelaceSums s = shoelace_sums(v);
  MassProps m;
  m.area = s.area();
  const Vec2 c = s.centroid_from_origin();
  m.centroid = c + s.origin;
  // polar/12 is J about the first vertex; the parallel-axis theorem moves it
  // to the centroid.
  m.polar_moment = s.polar / 12.0 - m.area * dot(c, c);
  return m;
}

double bounding_radius(std::span<const Vec2> v, Vec2 centre) {
  double r2 = 0.0;
  for (const Vec2 p : v) r2 = std::fmax(r2, dot(p - centre, p - centre));
  return std::sqrt(r2);
}

}  // namespace breccia
