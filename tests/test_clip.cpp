// overlap_convex and overlap_halfplane against independent computations: the
// convex hull of the candidate vertices (a method that shares no code with
// Sutherland-Hodgman), grid sampling, and closed forms.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

#include "geom/clip.hpp"
#include "geom/generate.hpp"
#include "geom/polygon.hpp"
#include "geom/rng.hpp"
#include "geom/trig.hpp"

using namespace breccia;

namespace {

using Poly = std::vector<Vec2>;

bool finite(Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }
bool finite(const Overlap& o) {
  return std::isfinite(o.area) && finite(o.centroid) && finite(o.chord) && finite(o.p1) && finite(o.p2);
}

Poly transform(const Poly& p, double angle, Vec2 shift) {
  const Rot q{det_cos(angle), det_sin(angle)};
  Poly out;
  for (const Vec2 v : p) out.push_back(rotate(q, v) + shift);
  return out;
}

// Signed distance of p inside convex CCW polygon (positive inside).
double inside_distance(const Poly& poly, Vec2 p) {
  double d = INFINITY;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vec2 e0 = poly[k], e = poly[(k + 1) % poly.size()] - e0;
    d = std::fmin(d, cross(e, p - e0) / length(e));
  }
  return d;
}

double boundary_distance(const Poly& poly, Vec2 p) {
  double d = INFINITY;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vec2 a = poly[k], e = poly[(k + 1) % poly.size()] - a;
    const double t = std::clamp(dot(p - a, e) / dot(e, e), 0.0, 1.0);
    d = std::fmin(d, length(p - (a + t * e)));
  }
  return d;
}

// One boundary crossing found directly from the edge pairs.
struct Crossing {
  Vec2 p;
  bool entering;  // A's boundary (walked CCW) enters B here
  bool generic;   // away from the edges' ends
};

std::vector<Crossing> crossings(const Poly& a, const Poly& b) {
  std::vector<Crossing> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Vec2 p = a[i], r = a[(i + 1) % a.size()] - p;
    for (std::size_t j = 0; j < b.size(); ++j) {
      const Vec2 q = b[j], s = b[(j + 1) % b.size()] - q;
      const double den = cross(r, s);
      if (std::fabs(den) <= 1e-14 * length(r) * length(s)) continue;  // parallel
      const double t = cross(q - p, s) / den, u = cross(q - p, r) / den;
      if (t < 0.0 || t > 1.0 || u < 0.0 || u > 1.0) continue;
      const double m = 1e-9;
      // A's edge r enters B where it crosses B's edge s from right to left.
      out.push_back({p + t * r, cross(s, r) > 0.0, t > m && t < 1.0 - m && u > m && u < 1.0 - m});
    }
  }
  return out;
}

// A ∩ B as the convex hull of A's vertices in B, B's in A and the edge
// crossings (Andrew's monotone chain), then its area and centroid.
struct HullResult {
  double area = 0.0;
  Vec2 centroid;
};

HullResult hull_overlap(const Poly& a, const Poly& b, double size) {
  std::vector<Vec2> pts;
  const double eps = 1e-12 * size;
  for (const Vec2 v : a)
    if (inside_distance(b, v) >= -eps) pts.push_back(v);
  for (const Vec2 v : b)
    if (inside_distance(a, v) >= -eps) pts.push_back(v);
  for (const Crossing& c : crossings(a, b)) pts.push_back(c.p);
  std::sort(pts.begin(), pts.end(), [](Vec2 l, Vec2 r) { return l.x < r.x || (l.x == r.x && l.y < r.y); });
  if (pts.size() < 3) return {};
  std::vector<Vec2> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  // Area and first moment from triangles about the hull's first point.
  HullResult r;
  Vec2 m{};
  for (std::size_t i = 1; i + 1 < h.size(); ++i) {
    const double t = 0.5 * cross(h[i] - h[0], h[i + 1] - h[0]);
    r.area += t;
    m = m + (t / 3.0) * (h[0] + h[i] + h[i + 1]);
  }
  if (r.area > 0.0) r.centroid = (1.0 / r.area) * m;
  return r;
}

struct Pair {
  Poly a, b;
  double size;  // the larger equivalent diameter, m
};

// B at a random direction and centre distance in [0, rA + rB]: every depth
// of overlap, and some pairs that miss.
Pair random_pair(Rng& rng) {
  const double da = rng.uniform(0.5, 2.0), db = rng.uniform(0.5, 2.0);
  Poly a = random_angular_polygon(rng, 3, 16, da);
  Poly b = random_angular_polygon(rng, 3, 16, db);
  const double reach = bounding_radius(a, {}) + bounding_radius(b, {});
  const double dir = rng.uniform(0.0, 2.0 * std::numbers::pi), dist = rng.uniform(0.0, reach);
  const Vec2 ca{rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0)};
  a = transform(a, rng.uniform(0.0, 6.3), ca);
  b = transform(b, rng.uniform(0.0, 6.3), ca + dist * Vec2{det_cos(dir), det_sin(dir)});
  return {a, b, std::fmax(da, db)};
}

bool overlap(const Poly& a, const Poly& b, Overlap& o) {
  return overlap_convex(a.data(), static_cast<int>(a.size()), b.data(), static_cast<int>(b.size()), o);
}

}  // namespace

// Tolerances. Both exact methods are sums of O(32) products of coordinates of
// size ~ size, so their area agrees to a few ulp of size^2 (measured: 4e-16
// size^2 over these pairs); 1e-12 size^2 leaves margin for ill-conditioned
// crossings of nearly parallel edges and still catches a 1e-11 relative error. The first
// moment (area x centroid) is held to 1e-12 size^3 for the same reason, which
// keeps the centroid test meaningful for sliver overlaps.
TEST_CASE("overlap_convex against the hull of candidate vertices and grid sampling") {
  Rng rng{101, 0};
  int overlapping = 0, two_crossing = 0, shallow = 0, grid_checked = 0;
  for (int t = 0; t < 2500; ++t) {
    const Pair pr = random_pair(rng);
    const double size = pr.size;
    Overlap o;
    const bool hit = overlap(pr.a, pr.b, o);
    const HullResult h = hull_overlap(pr.a, pr.b, size);
    INFO("pair " << t);
    if (!hit) {
      CHECK(h.area <= 1e-12 * size * size);
      continue;
    }
    ++overlapping;
    REQUIRE(finite(o));
    CHECK(std::fabs(o.area - h.area) <= 1e-12 * size * size);
    CHECK(length(o.centroid - h.centroid) * o.area <= 1e-12 * size * size * size);

    // Grid: midpoints of N x N cells over the intersection of the bounding
    // boxes. A cell is misjudged only if the boundary of A ∩ B passes through
    // it; that convex curve is four monotone arcs, which meet at most
    // 2W/hx + 2H/hy + 8 = 4N + 8 cells, so |A_grid - A| <= (4N + 8) hx hy.
    // The first moment about the grid centre errs by at most that times the
    // half-diagonal R, hence |dc| <= 2 R E_A / A_grid.
    if (t % 2 == 0) {
      Vec2 lo{-INFINITY, -INFINITY}, hi{INFINITY, INFINITY}, la = pr.a[0], ha = pr.a[0], lb = pr.b[0], hb = pr.b[0];
      for (const Vec2 v : pr.a) la = {std::fmin(la.x, v.x), std::fmin(la.y, v.y)}, ha = {std::fmax(ha.x, v.x), std::fmax(ha.y, v.y)};
      for (const Vec2 v : pr.b) lb = {std::fmin(lb.x, v.x), std::fmin(lb.y, v.y)}, hb = {std::fmax(hb.x, v.x), std::fmax(hb.y, v.y)};
      lo = {std::fmax(la.x, lb.x), std::fmax(la.y, lb.y)};
      hi = {std::fmin(ha.x, hb.x), std::fmin(ha.y, hb.y)};
      const int n = 128;
      const double hx = (hi.x - lo.x) / n, hy = (hi.y - lo.y) / n;
      const Vec2 mid = 0.5 * (lo + hi);
      double ag = 0.0;
      Vec2 mg{};
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const Vec2 p{lo.x + (i + 0.5) * hx, lo.y + (j + 0.5) * hy};
          if (inside_distance(pr.a, p) >= 0.0 && inside_distance(pr.b, p) >= 0.0) {
            ag += hx * hy;
            mg = mg + (hx * hy) * (p - mid);
          }
        }
      const double ea = (4.0 * n + 8.0) * hx * hy;
      CHECK(std::fabs(ag - o.area) <= ea);
      if (ag > 4.0 * ea) {
        ++grid_checked;
        const double r = 0.5 * length(hi - lo);
        CHECK(length((1.0 / ag) * mg + mid - o.centroid) <= 2.0 * r * ea / ag);
      }
    }

    // Crossing points and chord.
    const std::vector<Crossing> cs = crossings(pr.a, pr.b);
    const bool generic = std::all_of(cs.begin(), cs.end(), [](const Crossing& c) { return c.generic; });
    if (!generic) continue;
    CHECK(o.crossings == static_cast<int>(cs.size()));
    if (cs.size() != 2) continue;
    ++two_crossing;
    // Each computed point is within rounding of both boundaries: the clip's
    // interpolation errs by a few ulp of the coordinates (~size 1e-15).
    CHECK(boundary_distance(pr.a, o.p1) <= 1e-11 * size);
    CHECK(boundary_distance(pr.b, o.p1) <= 1e-11 * size);
    CHECK(boundary_distance(pr.a, o.p2) <= 1e-11 * size);
    CHECK(boundary_distance(pr.b, o.p2) <= 1e-11 * size);
    // P1 is where A's boundary enters B, P2 where it leaves.
    const Vec2 in = cs[0].entering ? cs[0].p : cs[1].p, out = cs[0].entering ? cs[1].p : cs[0].p;
    CHECK(cs[0].entering != cs[1].entering);
    CHECK(length(o.p1 - in) <= 1e-10 * size);
    CHECK(length(o.p2 - out) <= 1e-10 * size);
    // The chord is a sum of at most 32 edge vectors telescoping to p2 - p1.
    CHECK(length(o.chord - (o.p2 - o.p1)) <= 1e-13 * size);
    const double len = length(o.chord);
    REQUIRE(len > 0.0);
    const Vec2 normal = (1.0 / len) * Vec2{o.chord.y, -o.chord.x};
    const double aa = signed_area(pr.a), ab = signed_area(pr.b);
    // Shallow overlap: the normal points from A toward B.
    if (o.area < 0.05 * std::fmin(aa, ab)) {
      ++shallow;
      const Vec2 dc = mass_properties(pr.b).centroid - mass_properties(pr.a).centroid;
      CHECK(dot(normal, dc) > 0.0);
    }
  }
  MESSAGE(overlapping << " overlaps, " << two_crossing << " generic two-crossing, " << shallow << " shallow, "
                      << grid_checked << " grid centroids");
  CHECK(overlapping >= 2000);
  CHECK(two_crossing >= 1000);
  CHECK(shallow >= 200);
}

TEST_CASE("overlap_convex: one polygon inside the other") {
  Rng rng{202, 0};
  for (int t = 0; t < 300; ++t) {
    const double d = rng.uniform(0.5, 2.0);
    const Poly big = transform(random_angular_polygon(rng, 3, 16, d), rng.uniform(0.0, 6.3), {1.0, -2.0});
    const MassProps mb = mass_properties(big);
    // Shrunk about the centroid by s < 1: strictly inside.
    const double s = rng.uniform(0.05, 0.9);
    Poly small;
    for (const Vec2 v : big) small.push_back(mb.centroid + s * (v - mb.centroid));
    const MassProps ms = mass_properties(small);
    Overlap o1, o2;
    REQUIRE(overlap(big, small, o1));  // B inside A: every edge on B
    REQUIRE(overlap(small, big, o2));  // A inside B: every edge on A
    for (const Overlap& o : {o1, o2}) {
      CHECK(finite(o));
      CHECK(o.crossings == 0);
      CHECK(length(o.chord) <= 1e-14 * d);
      CHECK(std::fabs(o.area - ms.area) <= 1e-13 * ms.area);
      CHECK(length(o.centroid - ms.centroid) <= 1e-13 * d);
    }
  }
}

TEST_CASE("overlap_convex: degenerate contacts stay finite") {
  Rng rng{303, 0};
  for (int t = 0; t < 300; ++t) {
    const double d = rng.uniform(0.5, 2.0), size = d;
    const Poly a = transform(random_angular_polygon(rng, 3, 16, d), rng.uniform(0.0, 6.3),
                             {rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)});
    const MassProps ma = mass_properties(a);
    Overlap o;

    // Identical polygons.
    REQUIRE(overlap(a, a, o));
    CHECK(finite(o));
    CHECK(std::fabs(o.area - ma.area) <= 1e-13 * ma.area);
    CHECK(length(o.centroid - ma.centroid) <= 1e-13 * d);

    // Nearly identical (all edges parallel within rounding): the clip sees
    // sign flips of ~1e-16 along every edge.
    const Poly a2 = transform(a, 0.0, 1e-15 * d * Vec2{rng.uniform(-1, 1), rng.uniform(-1, 1)});
    REQUIRE(overlap(a, a2, o));
    CHECK(finite(o));
    CHECK(std::fabs(o.area - ma.area) <= 1e-12 * ma.area);

    // Vertex on vertex, touching only: B is A turned by 180 degrees about a
    // vertex of A, so the two meet at that point.
    const std::size_t k = rng.below(static_cast<std::uint32_t>(a.size()));
    Poly touch;
    for (const Vec2 v : a) touch.push_back(2.0 * a[k] - v);
    if (overlap(a, touch, o)) {
      CHECK(finite(o));
      CHECK(o.area <= 1e-13 * size * size);
    }

    // Vertex on vertex with overlap: B is A turned by a small angle about a vertex.
    const double ang = rng.uniform(-0.5, 0.5);
    const Rot q{det_cos(ang), det_sin(ang)};
    Poly pivot;
    for (const Vec2 v : a) pivot.push_back(a[k] + rotate(q, v - a[k]));
    REQUIRE(overlap(a, pivot, o));
    CHECK(finite(o));
    const HullResult h = hull_overlap(a, pivot, size);
    CHECK(std::fabs(o.area - h.area) <= 1e-12 * size * size);
    CHECK(length(o.centroid - h.centroid) * o.area <= 1e-12 * size * size * size);

    // Coincident edges: B is A slid along the direction of its edge k, so the
    // two have an edge on one line, in the same direction.
    const Vec2 e = a[(k + 1) % a.size()] - a[k];
    const Poly slid = transform(a, 0.0, rng.uniform(0.05, 0.6) * e);
    REQUIRE(overlap(a, slid, o));
    CHECK(finite(o));
    const HullResult hs = hull_overlap(a, slid, size);
    CHECK(std::fabs(o.area - hs.area) <= 1e-12 * size * size);
    CHECK(length(o.centroid - hs.centroid) * o.area <= 1e-12 * size * size * size);

    // Coincident edges, touching only: A mirrored across its edge k (the
    // mirror reverses the order, so reverse it back) and slid along it.
    const Vec2 u = (1.0 / length(e)) * e;
    Poly mirror;
    for (std::size_t i = a.size(); i-- > 0;) {
      const Vec2 r = a[i] - a[k];
      mirror.push_back(a[k] + 2.0 * dot(r, u) * u - r + rng.uniform(-0.3, 0.3) * e);
    }
    if (overlap(a, mirror, o)) {
      CHECK(finite(o));
      CHECK(o.area <= 1e-12 * size * size);
    }
  }
  // Axis-aligned squares sharing the lines of two edges: exact.
  const Poly s1{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, s2{{0.5, 0}, {1.5, 0}, {1.5, 1}, {0.5, 1}};
  Overlap o;
  REQUIRE(overlap(s1, s2, o));
  CHECK(o.area == doctest::Approx(0.5).epsilon(1e-15));
  CHECK(o.centroid.x == doctest::Approx(0.75).epsilon(1e-15));
  CHECK(o.centroid.y == doctest::Approx(0.5).epsilon(1e-15));
  CHECK(finite(o));
  // Chord: A's edges inside B run from (1, 0) ... (1, 1): the right edge.
  CHECK(o.chord.x == doctest::Approx(0.0));
  CHECK(o.chord.y == doctest::Approx(1.0));
  // Squares touching along a full edge, and at a corner only.
  const Poly s3{{1, 0}, {2, 0}, {2, 1}, {1, 1}}, s4{{1, 1}, {2, 1}, {2, 2}, {1, 2}};
  for (const Poly* p : {&s3, &s4})
    if (overlap(s1, *p, o)) {
      CHECK(finite(o));
      CHECK(o.area <= 1e-15);
    }
}

TEST_CASE("overlap_halfplane: a unit square cut by a line") {
  const Poly sq{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const double r2 = std::sqrt(0.5);
  Overlap o;
  for (const double a : {0.1, 0.3, 0.5, 0.9}) {
    INFO("a = " << a);
    // y <= a: the wall below, its normal up.
    REQUIRE(overlap_halfplane({0.0, 1.0}, a, sq.data(), 4, o));
    CHECK(o.area == doctest::Approx(a).epsilon(1e-14));
    CHECK(o.centroid.x == doctest::Approx(0.5).epsilon(1e-14));
    CHECK(o.centroid.y == doctest::Approx(0.5 * a).epsilon(1e-14));
    CHECK(o.crossings == 2);
    // perp-right of the chord is n = (0, 1): the chord runs from x = 1 to x = 0.
    CHECK(length(o.p1 - Vec2{1.0, a}) <= 1e-15);
    CHECK(length(o.p2 - Vec2{0.0, a}) <= 1e-15);
    CHECK(length(o.chord - Vec2{-1.0, 0.0}) <= 1e-15);
    // x >= 1 - a: the wall on the right, its normal pointing left.
    REQUIRE(overlap_halfplane({-1.0, 0.0}, -(1.0 - a), sq.data(), 4, o));
    CHECK(o.area == doctest::Approx(a).epsilon(1e-14));
    CHECK(o.centroid.x == doctest::Approx(1.0 - 0.5 * a).epsilon(1e-14));
    CHECK(o.centroid.y == doctest::Approx(0.5).epsilon(1e-14));
    CHECK(length(o.chord - Vec2{0.0, -1.0}) <= 1e-15);
  }
  // x + y <= c: a triangle for c <= 1, the square less a corner triangle above.
  for (const double c : {0.2, 0.7, 1.0, 1.4, 1.9}) {
    INFO("c = " << c);
    REQUIRE(overlap_halfplane({r2, r2}, c * r2, sq.data(), 4, o));
    double area, cx, len;
    if (c <= 1.0) {
      area = 0.5 * c * c;
      cx = c / 3.0;
      len = c * std::sqrt(2.0);
    } else {
      const double tri = 0.5 * (2.0 - c) * (2.0 - c);
      area = 1.0 - tri;
      cx = (0.5 - tri * (1.0 - (2.0 - c) / 3.0)) / area;
      len = (2.0 - c) * std::sqrt(2.0);
    }
    CHECK(o.area == doctest::Approx(area).epsilon(1e-14));
    CHECK(o.centroid.x == doctest::Approx(cx).epsilon(1e-14));
    CHECK(o.centroid.y == doctest::Approx(cx).epsilon(1e-14));
    CHECK(length(o.chord) == doctest::Approx(len).epsilon(1e-14));
    CHECK(dot(Vec2{o.chord.y, -o.chord.x}, Vec2{r2, r2}) > 0.0);
  }
  // Missing the square, and holding all of it.
  CHECK_FALSE(overlap_halfplane({0.0, 1.0}, -0.5, sq.data(), 4, o));
  REQUIRE(overlap_halfplane({0.0, 1.0}, 2.0, sq.data(), 4, o));
  CHECK(o.area == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(o.crossings == 0);
}

TEST_CASE("overlap_halfplane agrees with overlap_convex against a large wall polygon") {
  Rng rng{404, 0};
  for (int t = 0; t < 500; ++t) {
    const double d = rng.uniform(0.5, 2.0);
    const Poly b = transform(random_angular_polygon(rng, 3, 16, d), rng.uniform(0.0, 6.3), {});
    const double ang = rng.uniform(0.0, 6.3);
    const Vec2 n{det_cos(ang), det_sin(ang)}, tg = perp(n);
    const double off = rng.uniform(-0.5, 0.5) * d;
    // The wall as a 100 d square whose top edge is the line dot(p, n) = off.
    const double w = 100.0 * d;
    const Vec2 top = off * n;
    const Poly wall{top - w * n - w * tg, top - w * tg, top + w * tg, top - w * n + w * tg};
    Overlap oh, oc;
    const bool hh = overlap_halfplane(n, off, b.data(), static_cast<int>(b.size()), oh);
    const bool hc = overlap(wall, b, oc);
    REQUIRE(hh == hc);
    if (!hh) continue;
    // The wall polygon's coordinates are 100x larger: its rounding dominates.
    CHECK(std::fabs(oh.area - oc.area) <= 1e-12 * d * d);
    CHECK(length(oh.centroid - oc.centroid) * oh.area <= 1e-12 * d * d * d);
    CHECK(length(oh.chord - oc.chord) <= 1e-12 * d);
    CHECK(oh.crossings == oc.crossings);
    // clip_halfplane keeps the same region as a polygon.
    Vec2 kept[2 * kMaxOverlapVertices];
    const int m = clip_halfplane(b.data(), static_cast<int>(b.size()), n, off, kept);
    REQUIRE(m >= 3);
    CHECK(std::fabs(signed_area(std::span<const Vec2>(kept, static_cast<std::size_t>(m))) - oh.area) <= 1e-14 * d * d);
    for (int i = 0; i < m; ++i) CHECK(dot(n, kept[i]) <= off + 1e-15 * d);
  }
}
