#include "boundary/flexible.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "geom/polygon.hpp"
#include "geom/trig.hpp"

namespace breccia {
namespace {

Vec2 vertex_position(const Bodies& b, std::int32_t body, std::int32_t v) {
  return Vec2{b.x[body], b.y[body]} + rotate(Rot{b.qc[body], b.qs[body]}, b.local[v]);
}

// Which body owns global vertex v (vbegin is increasing).
std::int32_t owner(const Bodies& b, std::int32_t v) {
  std::int32_t lo = 0, hi = static_cast<std::int32_t>(b.size()) - 1;
  while (lo < hi) {
    const std::int32_t mid = (lo + hi + 1) / 2;
    if (b.vbegin[mid] <= v) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

}  // namespace

AssemblyExtent assembly_extent(const World& w) {
  const Bodies& b = w.bodies;
  AssemblyExtent e;
  double as = 0.0, ax = 0.0, ay = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    as += b.area[i];
    ax += b.area[i] * b.x[i];
    ay += b.area[i] * b.y[i];
  }
  if (!(as > 0.0)) return e;
  e.centroid = {ax / as, ay / as};
  double ixx = 0.0, iyy = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double dx = b.x[i] - e.centroid.x, dy = b.y[i] - e.centroid.y;
    // A body's own second moments: from its vertices (the polygon formula
    // about its centroid, in the world frame).
    double jxx = 0.0, jyy = 0.0;
    const std::int32_t v0 = b.vbegin[i], n = b.vcount[i];
    const Rot q{b.qc[i], b.qs[i]};
    for (std::int32_t k = 0; k < n; ++k) {
      const Vec2 p0 = rotate(q, b.local[v0 + k]), p1 = rotate(q, b.local[v0 + (k + 1) % n]);
      const double cr = cross(p0, p1);
      jxx += (p0.x * p0.x + p0.x * p1.x + p1.x * p1.x) * cr;
      jyy += (p0.y * p0.y + p0.y * p1.y + p1.y * p1.y) * cr;
    }
    ixx += b.area[i] * dx * dx + jxx / 12.0;
    iyy += b.area[i] * dy * dy + jyy / 12.0;
  }
  e.width = 4.0 * std::sqrt(ixx / as);
  e.height = 4.0 * std::sqrt(iyy / as);
  e.area = std::numbers::pi * e.width * e.height / 4.0;
  return e;
}

void detect_perimeter(FlexibleBoundary& fb, const World& w) {
  const Bodies& b = w.bodies;
  fb.vertex.clear();
  fb.body.clear();
  if (b.size() == 0) return;
  if (fb.sectors <= 0) {
    // About two sectors per perimeter particle: N^(1/2) particles span the
    // perimeter of a round assembly, pi N^(1/2) of them around it.
    fb.sectors = static_cast<int>(2.0 * std::numbers::pi * std::sqrt(static_cast<double>(b.size())));
    if (fb.sectors < 8) fb.sectors = 8;
  }
  double ax = 0.0, ay = 0.0, at = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    ax += b.area[i] * b.x[i];
    ay += b.area[i] * b.y[i];
    at += b.area[i];
  }
  const Vec2 c{ax / at, ay / at};
  const int m = fb.sectors;
  std::vector<double> best(m, -1.0);
  std::vector<std::int32_t> pick(m, -1);
  for (std::size_t i = 0; i < b.size(); ++i)
    for (std::int32_t v = b.vbegin[i]; v < b.vbegin[i] + b.vcount[i]; ++v) {
      const Vec2 p = vertex_position(b, static_cast<std::int32_t>(i), v) - c;
      const double r2 = dot(p, p);
      double phi = det_atan2(p.y, p.x);
      if (phi < 0.0) phi += 2.0 * std::numbers::pi;
      int s = static_cast<int>(phi / (2.0 * std::numbers::pi) * m);
      if (s >= m) s = m - 1;
      if (r2 > best[s]) {  // ties keep the lower vertex id: deterministic
        best[s] = r2;
        pick[s] = v;
      }
    }
  // One entry per body, ordered by the angle of its centroid (a body chosen by
  // two sectors appears once).
  std::vector<std::pair<double, std::int32_t>> chosen;
  std::vector<std::int32_t> chosen_vertex;
  for (int s = 0; s < m; ++s) {
    if (pick[s] < 0) continue;
    const std::int32_t i = owner(b, pick[s]);
    bool seen = false;
    for (const auto& q : chosen) seen = seen || q.second == i;
    if (seen) continue;
    double phi = det_atan2(b.y[i] - c.y, b.x[i] - c.x);
    if (phi < 0.0) phi += 2.0 * std::numbers::pi;
    chosen.emplace_back(phi, i);
    chosen_vertex.push_back(pick[s]);
  }
  std::vector<std::size_t> order(chosen.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t z) {
    return chosen[a].first != chosen[z].first ? chosen[a].first < chosen[z].first
                                              : chosen[a].second < chosen[z].second;
  });
  for (const std::size_t k : order) {
    fb.body.push_back(chosen[k].second);
    fb.vertex.push_back(chosen_vertex[k]);
  }
}

namespace {

// Area, centroid and extent of the polygon through the listed bodies'
// centroids (area 0 when it has fewer than 3 corners or is degenerate).
struct PerimeterShape {
  double area = 0.0, width = 0.0, height = 0.0;
  Vec2 centroid;
};

PerimeterShape perimeter_shape(const std::vector<std::int32_t>& body, const Bodies& b) {
  PerimeterShape g;
  const std::size_t n = body.size();
  if (n < 3) return g;
  std::vector<Vec2> p(n);
  for (std::size_t k = 0; k < n; ++k) p[k] = {b.x[body[k]], b.y[body[k]]};
  // Area, centroid and second moments, shifted to the centroid.
  const ShoelaceSums s = shoelace_sums(p);
  const double area = s.area();
  if (!(area > 0.0)) return g;
  const Vec2 cen = s.centroid_from_origin();
  const double jx = s.ixx / 12.0 - area * cen.x * cen.x;
  const double jy = s.iyy / 12.0 - area * cen.y * cen.y;
  g.area = area;
  g.centroid = s.origin + cen;
  g.width = 4.0 * std::sqrt(jx / area);
  g.height = 4.0 * std::sqrt(jy / area);
  return g;
}

// Adds weight x the loads of the polygon through `body` (edge k -> k+1,
// counter-clockwise, has outward normal-length (dy, -dx); the traction of a
// compressive stress pushes inward: F = -sigma . (n l), half to each end) to
// bodies.ex/ey, and returns weight x sum of -F x about `c` (Pa m^2).
Vec2 add_perimeter_loads(const FlexibleBoundary& fb, const std::vector<std::int32_t>& body, double weight, Vec2 c,
                         Bodies& b) {
  const std::size_t n = body.size();
  std::vector<Vec2> p(n), f(n, Vec2{});
  for (std::size_t k = 0; k < n; ++k) p[k] = {b.x[body[k]], b.y[body[k]]};
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t k1 = (k + 1) % n;
    const Vec2 d = p[k1] - p[k];
    const Vec2 nl{d.y, -d.x};
    const Vec2 force{-(fb.sxx * nl.x), -(fb.syy * nl.y)};
    f[k] = f[k] + 0.5 * force;
    f[k1] = f[k1] + 0.5 * force;
  }
  Vec2 moment{};
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t i = body[k];
    const Vec2 fk = weight == 1.0 ? f[k] : weight * f[k];
    b.ex[i] += fk.x;
    b.ey[i] += fk.y;
    moment.x -= fk.x * (p[k].x - c.x);
    moment.y -= fk.y * (p[k].y - c.y);
  }
  return moment;
}

}  // namespace

void boundary_geometry(FlexibleBoundary& fb, const World& w, double blend) {
  fb.area = 0.0;
  const PerimeterShape g = perimeter_shape(fb.body, w.bodies);
  if (!(g.area > 0.0)) return;
  PerimeterShape q = g;
  if (!fb.prev_body.empty() && blend < 1.0) {
    // The old perimeter's weight fades with its loads (a degenerate old
    // polygon carries no load, and no weight).
    const PerimeterShape o = perimeter_shape(fb.prev_body, w.bodies);
    if (o.area > 0.0) {
      const double a = blend, z = 1.0 - blend;
      q.area = a * g.area + z * o.area;
      q.width = a * g.width + z * o.width;
      q.height = a * g.height + z * o.height;
      q.centroid = a * g.centroid + z * o.centroid;
    }
  }
  fb.area = q.area;
  fb.centroid = q.centroid;
  fb.width = q.width;
  fb.height = q.height;
}

void apply_boundary_loads(FlexibleBoundary& fb, World& w, double blend) {
  Bodies& b = w.bodies;
  std::fill(b.ex.begin(), b.ex.end(), 0.0);
  std::fill(b.ey.begin(), b.ey.end(), 0.0);
  std::fill(b.et.begin(), b.et.end(), 0.0);
  fb.sxx_applied = fb.syy_applied = 0.0;
  const PerimeterShape now = perimeter_shape(fb.body, b);
  if (!(now.area > 0.0)) {
    fb.area = 0.0;
    return;
  }
  const PerimeterShape old = blend < 1.0 && !fb.prev_body.empty() ? perimeter_shape(fb.prev_body, b) : PerimeterShape{};
  const double a = old.area > 0.0 ? blend : 1.0;
  boundary_geometry(fb, w, a);
  Vec2 m = add_perimeter_loads(fb, fb.body, a, a == 1.0 ? fb.centroid : now.centroid, b);
  if (a < 1.0) m = m + add_perimeter_loads(fb, fb.prev_body, 1.0 - a, old.centroid, b);
  fb.sxx_applied = m.x / fb.area;
  fb.syy_applied = m.y / fb.area;
}

}  // namespace breccia
