// Counts the floating-point operations the scalar reference does per pair
// (overlap_convex + contact_from_overlap, lib/geom/clip.cpp and
// lib/collide/contact_geometry.hpp), for the roofline in docs/performance.md.
// A transcription of the two over a counting number type; bench_narrow checks
// that it reproduces the reference's bits, so the count is of the same work.
// Compares are not counted (as in docs/performance.md).
#pragma once
#include <cmath>
#include <cstdint>

namespace breccia::bench {

struct FlopCounts {
  std::int64_t add = 0, sub = 0, mul = 0, div = 0, sqrt = 0;
  std::int64_t total() const { return add + sub + mul + div + sqrt; }
};
inline FlopCounts g_flops;

struct Cd {
  double v = 0.0;
  Cd() = default;
  Cd(double x) : v(x) {}  // NOLINT: implicit from constants
};
inline Cd operator+(Cd a, Cd b) { ++g_flops.add; return {a.v + b.v}; }
inline Cd operator-(Cd a, Cd b) { ++g_flops.sub; return {a.v - b.v}; }
inline Cd operator*(Cd a, Cd b) { ++g_flops.mul; return {a.v * b.v}; }
inline Cd operator/(Cd a, Cd b) { ++g_flops.div; return {a.v / b.v}; }
inline Cd operator-(Cd a) { return {-a.v}; }
inline bool operator>=(Cd a, Cd b) { return a.v >= b.v; }
inline bool operator>(Cd a, Cd b) { return a.v > b.v; }
inline bool operator<(Cd a, Cd b) { return a.v < b.v; }
inline bool operator!=(Cd a, Cd b) { return a.v != b.v; }
inline Cd csqrt(Cd a) { ++g_flops.sqrt; return {std::sqrt(a.v)}; }

struct CV {
  Cd x, y;
};
inline CV operator+(CV a, CV b) { return {a.x + b.x, a.y + b.y}; }
inline CV operator-(CV a, CV b) { return {a.x - b.x, a.y - b.y}; }
inline CV operator*(Cd s, CV a) { return {s * a.x, s * a.y}; }
inline Cd ccross(CV a, CV b) { return a.x * b.y - a.y * b.x; }
inline Cd clength(CV a) { return csqrt(a.x * a.x + a.y * a.y); }

struct CountedResult {
  bool hit = false;
  double area = 0, cx = 0, cy = 0, nx = 0, ny = 0, depth = 0;
};

/// overlap_convex + contact_from_overlap (area-depth law outputs).
inline CountedResult counted_pair(const double* a, int na, const double* b, int nb, CV ca, CV cb, Cd lmin) {
  constexpr int kMax = 40;
  struct Poly {
    CV v[kMax];
    unsigned char lab[kMax];
    int n = 0;
  } p, q;
  p.n = na;
  for (int k = 0; k < na; ++k) {
    p.v[k] = {a[2 * k], a[2 * k + 1]};
    p.lab[k] = 0;
  }
  Poly* src = &p;
  Poly* dst = &q;
  for (int e = 0; e < nb && src->n > 0; ++e) {
    const CV e0{b[2 * e], b[2 * e + 1]};
    const int e1i = e + 1 == nb ? 0 : e + 1;
    const CV e1{b[2 * e1i], b[2 * e1i + 1]};
    dst->n = 0;
    const CV ev = e1 - e0;
    for (int k = 0; k < src->n; ++k) {
      const CV cur = src->v[k], nxt = src->v[k + 1 == src->n ? 0 : k + 1];
      const Cd dc = ccross(ev, cur - e0), dn = ccross(ev, nxt - e0);
      const bool cin = dc >= 0.0, nin = dn >= 0.0;
      if (cin) {
        dst->v[dst->n] = cur;
        dst->lab[dst->n++] = src->lab[k];
      }
      if (cin != nin) {
        const Cd t = dc / (dc - dn);
        dst->v[dst->n] = cur + t * (nxt - cur);
        dst->lab[dst->n++] = cin ? 1 : src->lab[k];
      }
    }
    Poly* t = src;
    src = dst;
    dst = t;
  }
  CountedResult r;
  const int n = src->n;
  if (n < 3) return r;
  const CV o = src->v[0];
  Cd a2 = 0.0, sx = 0.0, sy = 0.0;
  for (int k = 1; k + 1 < n; ++k) {
    const CV pp = src->v[k] - o, qq = src->v[k + 1] - o;
    const Cd w = ccross(pp, qq);
    a2 = a2 + w;
    sx = sx + (pp.x + qq.x) * w;
    sy = sy + (pp.y + qq.y) * w;
  }
  if (!(a2 > 0.0)) return r;
  const Cd area = Cd(0.5) * a2;
  const Cd a3 = Cd(3.0) * a2;
  const CV c = o + CV{sx / a3, sy / a3};  // 3.0 * a2 once (the compiler shares it)
  CV sum{0.0, 0.0};
  Cd moment = 0.0;
  int crossings = 0;
  CV pts[2];
  for (int k = 0; k < n; ++k) {
    const int kn = k + 1 == n ? 0 : k + 1;
    if (src->lab[k] == 0) {
      const CV e = src->v[kn] - src->v[k];
      sum = sum + e;
      moment = moment + ccross(Cd(0.5) * (src->v[kn] + src->v[k]), CV{e.y, -e.x});
    }
    const int kp = k == 0 ? n - 1 : k - 1;
    if (src->lab[kp] != src->lab[k]) {
      if (crossings < 2) pts[src->lab[k] == 0 ? 0 : 1] = src->v[k];
      ++crossings;
    }
  }
  CV p1, p2;
  if (crossings == 2) {
    p1 = pts[0];
    p2 = pts[1];
  } else {
    p1 = c - Cd(0.5) * sum;
    p2 = c + Cd(0.5) * sum;
  }
  // contact_from_overlap
  const Cd L = clength(sum);
  CV nv{sum.y, -sum.x};
  const Cd L0 = clength(nv);
  CV cn = L0 > 0.0 ? (Cd(1.0) / L0) * nv : CV{1.0, 0.0};
  (void)cn;
  if (L < lmin) {
    CV u = cb - ca;
    const Cd d = clength(u);
    u = d > 0.0 ? (Cd(1.0) / d) * u : CV{1.0, 0.0};
    nv = nv + (lmin - L) * u;
  }
  const Cd nl = clength(nv);
  const CV nrm = nl > 0.0 ? (Cd(1.0) / nl) * nv : CV{1.0, 0.0};
  const Cd depth = area / (L > lmin ? L : lmin);
  CV mid = Cd(0.5) * (p1 + p2);
  if (L > 0.0) {
    const CV f{sum.y, -sum.x};
    const CV t = (Cd(1.0) / L) * sum;
    const Cd txf = ccross(t, f);
    if (txf != 0.0) mid = mid + ((moment - ccross(mid, f)) / txf) * t;
  }
  (void)mid;
  r.hit = true;
  r.area = area.v;
  r.cx = c.x.v;
  r.cy = c.y.v;
  r.nx = nrm.x.v;
  r.ny = nrm.y.v;
  r.depth = depth.v;
  return r;
}

}  // namespace breccia::bench
