#include "geom/clip.hpp"

namespace breccia {
namespace {

// Edge labels of the working polygon: the edge that starts at vertex k lies on
// A's boundary (kOnA) or on B's (kOnB).
enum : unsigned char { kOnA = 0, kOnB = 1 };

struct Poly {
  Vec2 v[kMaxOverlapVertices];
  unsigned char label[kMaxOverlapVertices];
  int n = 0;
};

// Keeps the part of `in` left of the directed line e0 -> e1 (inside B).
void clip_by_edge(const Poly& in, Vec2 e0, Vec2 e1, Poly& out) {
  out.n = 0;
  const Vec2 e = e1 - e0;
  for (int k = 0; k < in.n; ++k) {
    const Vec2 cur = in.v[k];
    const Vec2 nxt = in.v[k + 1 == in.n ? 0 : k + 1];
    const double dc = cross(e, cur - e0);
    const double dn = cross(e, nxt - e0);
    const bool cin = dc >= 0.0, nin = dn >= 0.0;
    if (cin) {
      out.v[out.n] = cur;
      out.label[out.n++] = in.label[k];
    }
    if (cin != nin) {
      const double t = dc / (dc - dn);
      out.v[out.n] = cur + t * (nxt - cur);
      // Leaving B: the next edge runs along B's clip edge. Entering: along in's edge.
      out.label[out.n++] = cin ? static_cast<unsigned char>(kOnB) : in.label[k];
    }
  }
}

// Area, centroid (shoelace about the first vertex for accuracy).
bool area_centroid(const Vec2* v, int n, double& area, Vec2& c) {
  if (n < 3) return false;
  const Vec2 o = v[0];
  double a2 = 0.0, cx = 0.0, cy = 0.0;
  for (int k = 1; k + 1 < n; ++k) {
    const Vec2 p = v[k] - o, q = v[k + 1] - o;
    const double w = cross(p, q);
    a2 += w;
    cx += (p.x + q.x) * w;
    cy += (p.y + q.y) * w;
  }
  if (!(a2 > 0.0)) return false;
  area = 0.5 * a2;
  c = o + Vec2{cx / (3.0 * a2), cy / (3.0 * a2)};
  return true;
}

}  // namespace

bool overlap_convex(const Vec2* a, int na, const Vec2* b, int nb, Overlap& out) {
  Poly p, q;
  p.n = na;
  for (int k = 0; k < na; ++k) {
    p.v[k] = a[k];
    p.label[k] = kOnA;
  }
  Poly* src = &p;
  Poly* dst = &q;
  for (int e = 0; e < nb && src->n > 0; ++e) {
    clip_by_edge(*src, b[e], b[e + 1 == nb ? 0 : e + 1], *dst);
    Poly* t = src;
    src = dst;
    dst = t;
  }
  double area;
  Vec2 c;
  if (!area_centroid(src->v, src->n, area, c)) return false;
  Overlap o;
  o.area = area;
  o.centroid = c;
  Vec2 sum{0.0, 0.0};
  int crossings = 0;
  Vec2 pts[2];
  for (int k = 0; k < src->n; ++k) {
    const int kn = k + 1 == src->n ? 0 : k + 1;
    if (src->label[k] == kOnA) {
      const Vec2 e = src->v[kn] - src->v[k];
      sum = sum + e;
      o.moment += cross(0.5 * (src->v[kn] + src->v[k]), Vec2{e.y, -e.x});
    }
    const int kp = k == 0 ? src->n - 1 : k - 1;
    if (src->label[kp] != src->label[k]) {
      // Entry into B's interior along A (label B -> A) is P1, exit is P2.
      if (crossings < 2) pts[src->label[k] == kOnA ? 0 : 1] = src->v[k];
      else pts[0] = pts[1] = Vec2{};
      ++crossings;
    }
  }
  o.chord = sum;
  o.crossings = crossings;
  if (crossings == 2) {
    o.p1 = pts[0];
    o.p2 = pts[1];
  } else {
    // Not two crossings: report the chord's ends as centred on the contact point.
    o.p1 = c - 0.5 * sum;
    o.p2 = c + 0.5 * sum;
  }
  out = o;
  return true;
}

int clip_halfplane(const Vec2* v, int nv, Vec2 n, double offset, Vec2* out) {
  int m = 0;
  for (int k = 0; k < nv; ++k) {
    const Vec2 cur = v[k], nxt = v[k + 1 == nv ? 0 : k + 1];
    const double dc = offset - dot(n, cur), dn = offset - dot(n, nxt);
    const bool cin = dc >= 0.0, nin = dn >= 0.0;
    if (cin) out[m++] = cur;
    if (cin != nin) out[m++] = cur + (dc / (dc - dn)) * (nxt - cur);
  }
  return m;
}

bool overlap_halfplane(Vec2 n, double offset, const Vec2* b, int nb, Overlap& out) {
  Vec2 w[kMaxOverlapVertices];
  int m = 0;
  // The chord is the wall line's segment inside b: the two intersection points
  // made by the clip, ordered along t = perp(n) so that perp-right of it is n.
  const Vec2 t = perp(n);
  double lo = 0.0, hi = 0.0;
  int crossings = 0;
  for (int k = 0; k < nb; ++k) {
    const Vec2 cur = b[k], nxt = b[k + 1 == nb ? 0 : k + 1];
    const double dc = offset - dot(n, cur), dn = offset - dot(n, nxt);
    const bool cin = dc >= 0.0, nin = dn >= 0.0;
    if (cin) w[m++] = cur;
    if (cin != nin) {
      const Vec2 x = cur + (dc / (dc - dn)) * (nxt - cur);
      w[m++] = x;
      const double s = dot(t, x);
      if (crossings == 0 || s < lo) lo = s;
      if (crossings == 0 || s > hi) hi = s;
      ++crossings;
    }
  }
  double area;
  Vec2 c;
  if (!area_centroid(w, m, area, c)) return false;
  Overlap o;
  o.area = area;
  o.centroid = c;
  const Vec2 base = offset * n;
  o.p1 = base + lo * t;
  o.p2 = base + hi * t;
  o.chord = o.p2 - o.p1;
  o.crossings = crossings;
  out = o;
  return true;
}

}  // namespace breccia
