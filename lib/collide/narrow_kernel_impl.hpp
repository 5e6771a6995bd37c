// The narrow-phase kernel, written once over a wide type W (lib/collide/simd.hpp)
// and included by narrow_kernel.cpp (W = Scalar), narrow_kernel_avx2.cpp and
// narrow_kernel_avx512.cpp. Include it from nowhere else.
//
// What each lane computes is overlap_convex (lib/geom/clip.cpp) followed by
// contact_from_overlap (lib/collide/contact_geometry.hpp), operation for
// operation. Only the bookkeeping differs, so that no lane ever moves its
// polygon by a lane-dependent amount:
//
// * The working polygon lives in slots 0..C-1 (C is the same for every lane
//   of a batch). A slot may be a *copy* of the next slot (flag DUP): a run of
//   equal slots stands for one vertex. Slot 0 always holds the first vertex of
//   the scalar polygon (the one the shoelace sum is taken about), and the
//   slots in order, runs collapsed, are exactly the scalar polygon.
// * Clipping by one edge keeps a contiguous run of slots (convexity; a lane
//   whose in/out pattern has more than one run falls back to the scalar
//   reference). Out slots all become copies of the entering crossing X_en;
//   the exiting crossing X_exit goes into the first out slot. When only one
//   slot is out (two new points for one slot), the slots after it move up by
//   one until a copy absorbs the move, or the batch grows by one slot.
// * The sums (area, centroid, chord, moment) run over the slots in order: a
//   run of copies adds exact zeros (x - x = +0, 0 * y = +-0, and a sum that
//   starts at +0 is never -0), so they equal the scalar sums bit for bit.
// * Only the edges of B that may cut A are clipped by (narrow_classify, with a
//   margin that makes skipping an edge exact); a lane with fewer such edges
//   than its batch clips by a zero-length edge, which keeps every vertex.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "collide/narrow_kernel.hpp"
#include "collide/simd.hpp"

namespace breccia {
namespace {

inline constexpr int kKernelMaxVertices = 16;                      // geom/polygon.hpp kMaxVertices
inline constexpr int kKernelSlots = 2 * kKernelMaxVertices + 2;    // geom/clip.hpp kMaxOverlapVertices
inline constexpr double kKernelChordMinFraction = 0.01;            // contact_geometry.hpp

// Per-lane scalars of one batch, staged one batch ahead (so that the scalar
// stores have reached the cache when the vector loads read them).
template <class W>
struct alignas(64) KernelMeta {
  static constexpr int N = W::N;
  alignas(64) std::int64_t abase[N], na[N], bbase[N], nb[N], edges[N], ncap[N];
  alignas(64) double cax[N], cay[N], cbx[N], cby[N], lmin[N], scale[N];
  int lanes = 0;  // valid lanes (the rest repeat the last pair)
  int na_max = 0, nb_max = 0, clips = 0;
};

// Flags are kept as doubles 0.0 / 1.0 (one blend to update, one compare to
// read), which suits every width alike.
template <class W>
struct alignas(64) KernelBatch {
  static constexpr int N = W::N;
  // Working polygon (SoA: slot-major, lane-minor).
  alignas(64) double x[kKernelSlots + 1][N];
  alignas(64) double y[kKernelSlots + 1][N];
  alignas(64) double lb[kKernelSlots + 1][N];   // 1: the edge starting at the slot lies on B (else on A)
  alignas(64) double dup[kKernelSlots + 1][N];  // 1: the slot is a copy of the next one
  alignas(64) double dc[kKernelSlots + 1][N];   // per clip: cross(e, v - e0)
  // B's vertices, B[0] repeated in every slot past a lane's last.
  alignas(64) double bx[kKernelMaxVertices + 1][N], by[kKernelMaxVertices + 1][N];
};

template <class W>
struct KernelResult {
  using F = typename W::F;
  using M = typename W::M;
  M hit, fallback;
  F area, cx, cy, chx, chy, moment, p1x, p1y, p2x, p2y, crossings;
  F nx, ny, cnx, cny, depth, chord, midx, midy;
};

// Lane l of the batch holds pair first + l (the last pair again past the end).
template <class W>
void stage_meta(KernelMeta<W>& m, const KernelBodies& b, const KernelPairs& p, std::size_t first, bool clip) {
  constexpr int N = W::N;
  const std::size_t left = p.count - first;
  m.lanes = static_cast<int>(left < static_cast<std::size_t>(N) ? left : N);
  int na_max = 0, nb_max = 0, clips = 0;
  for (int l = 0; l < N; ++l) {
    const std::size_t k = first + static_cast<std::size_t>(l < m.lanes ? l : m.lanes - 1);
    const std::int32_t i = p.i[k], j = p.j[k];
    const int na = b.vcount[i], nb = b.vcount[j];
    na_max = std::max(na_max, na);
    nb_max = std::max(nb_max, nb);
    m.abase[l] = 2 * static_cast<std::int64_t>(b.vbegin[i]);
    m.bbase[l] = 2 * static_cast<std::int64_t>(b.vbegin[j]);
    m.na[l] = na;
    m.nb[l] = nb;
    if (clip) {
      m.cax[l] = b.x[i];
      m.cay[l] = b.y[i];
      m.cbx[l] = b.x[j];
      m.cby[l] = b.y[j];
      m.lmin[l] = kKernelChordMinFraction * std::min(b.radius[i], b.radius[j]);
      // The edges that may cut, in order, four bits each.
      std::uint32_t c = p.cap[k];
      std::uint64_t packed = 0;
      int t = 0;
      for (; c != 0; c &= c - 1, ++t) packed |= static_cast<std::uint64_t>(__builtin_ctz(c)) << (4 * t);
      m.edges[l] = static_cast<std::int64_t>(packed);
      m.ncap[l] = t;
      clips = std::max(clips, t);
    } else {
      // The largest coordinate magnitude of the two polygons, bounded through
      // the bounding circles.
      const double s = std::max(std::max(std::fabs(b.x[i]), std::fabs(b.y[i])),
                                std::max(std::fabs(b.x[j]), std::fabs(b.y[j])));
      m.scale[l] = (s + 2.0 * std::max(b.radius[i], b.radius[j])) * 0x1p-30;
    }
  }
  m.na_max = na_max;
  m.nb_max = nb_max;
  m.clips = clips;
}

// A's vertices into slots 0..na_max-1, copies of A[0] past a lane's last;
// B's into bx/by 0..nb_max, B[0] past a lane's last.
template <class W>
void load_polygons(KernelBatch<W>& kb, const KernelMeta<W>& m, const double* world) {
  using F = typename W::F;
  using M = typename W::M;
  using I = typename W::I;
  W::load_polygons(world, m.abase, m.na, m.na_max, kb.x, kb.y);
  W::load_polygons(world, m.bbase, m.nb, m.nb_max + 1, kb.bx, kb.by);
  const I na = W::loadi(m.na), nb = W::loadi(m.nb);
  const F ax = W::load(kb.x[0]), ay = W::load(kb.y[0]), bx = W::load(kb.bx[0]), by = W::load(kb.by[0]);
  const F zero = W::set1(0.0), one = W::set1(1.0);
  for (int s = 0; s < m.na_max; ++s) {
    const M real = W::lti(W::set1i(s), na);
    W::store(kb.x[s], W::select(real, W::load(kb.x[s]), ax));
    W::store(kb.y[s], W::select(real, W::load(kb.y[s]), ay));
    W::store(kb.lb[s], zero);
    W::store(kb.dup[s], W::select(real, zero, one));
  }
  for (int s = 1; s <= m.nb_max; ++s) {
    const M real = W::lti(W::set1i(s), nb);
    W::store(kb.bx[s], W::select(real, W::load(kb.bx[s]), bx));
    W::store(kb.by[s], W::select(real, W::load(kb.by[s]), by));
  }
}

// narrow_classify: per lane, the edges of B that may cut A, or kSeparated;
// with margin, also how far (m) the pair may move (relative motion of A's
// vertices against B's edges) before that answer could change: the smallest
// clearance of the skipped edges, or for a separated pair the largest
// clearance of a separating edge, each less a rounding allowance of 4 T
// (3 T covers the growth of T itself under rotation and a scale change up
// to 1.5x, see narrowphase.cpp; the rest the rounding of dc). |e.x| + |e.y|
// >= |e| makes each clearance an underestimate.
template <class W>
void classify_batch(KernelBatch<W>& kb, const KernelMeta<W>& m, const double* world, std::size_t first,
                    std::uint32_t* cap, double* margin) {
  using F = typename W::F;
  using M = typename W::M;
  constexpr int N = W::N;
  load_polygons<W>(kb, m, world);
  const F scale = W::load(m.scale);
  M sep = W::mfalse();
  unsigned keep[kKernelMaxVertices] = {}, sepe[kKernelMaxVertices] = {};
  alignas(64) double mk[kKernelMaxVertices][N], ms[kKernelMaxVertices][N];
  const F four = W::set1(4.0);
  for (int e = 0; e < m.nb_max; ++e) {
    const F e0x = W::load(kb.bx[e]), e0y = W::load(kb.by[e]);
    const F exx = W::load(kb.bx[e + 1]) - e0x, exy = W::load(kb.by[e + 1]) - e0y;
    const F norm1 = W::max(exx, -exx) + W::max(exy, -exy);
    const F T = norm1 * scale;
    F lo = W::set1(HUGE_VAL), hi = W::set1(-HUGE_VAL);
    for (int s = 0; s < m.na_max; ++s) {
      const F d = exx * (W::load(kb.y[s]) - e0y) - exy * (W::load(kb.x[s]) - e0x);
      lo = W::min(lo, d);
      hi = W::max(hi, d);
    }
    const M out = W::lt(hi, -T);
    sep = W::mor(sep, out);
    keep[e] = W::bits(W::gt(lo, T));  // every vertex safely inside: the clip is a no-op
    if (margin) {
      // (zero-length padding edges give inf or NaN here; no lane reads them)
      sepe[e] = W::bits(out);
      W::store(mk[e], (lo - four * T) / norm1);
      W::store(ms[e], (-hi - four * T) / norm1);
    }
  }
  const unsigned sepbits = W::bits(sep);
  for (int l = 0; l < m.lanes; ++l) {
    const int nbl = static_cast<int>(m.nb[l]);
    std::uint32_t c = 0;
    for (int e = 0; e < nbl; ++e)
      if (!(keep[e] >> l & 1u)) c |= 1u << e;
    const bool separated = (sepbits >> l & 1u) != 0;
    cap[first + static_cast<std::size_t>(l)] = separated ? kSeparated : c;
    if (!margin) continue;
    double g = separated ? -HUGE_VAL : HUGE_VAL;
    for (int e = 0; e < nbl; ++e) {
      if (separated && (sepe[e] >> l & 1u)) g = std::max(g, ms[e][l]);
      if (!separated && (keep[e] >> l & 1u)) g = std::min(g, mk[e][l]);
    }
    margin[first + static_cast<std::size_t>(l)] = g;
  }
}

// Sutherland-Hodgman over the batch: clip the working polygon (A) by each
// edge of B that may cut it, in B's order. Returns the slot count C; alive:
// lanes whose polygon is not empty; fallback: lanes left to the reference.
template <class W>
int clip_batch(KernelBatch<W>& kb, const KernelMeta<W>& m, const double* world, typename W::M& alive,
               typename W::M& fallback, KernelStats* st) {
  using F = typename W::F;
  using M = typename W::M;
  using I = typename W::I;
  load_polygons<W>(kb, m, world);
  const I packed = W::loadi(m.edges), ncap = W::loadi(m.ncap), nb = W::loadi(m.nb);
  const I zeroi = W::set1i(0), onei = W::set1i(1);
  const F zero = W::set1(0.0), one = W::set1(1.0);
  int C = m.na_max;
  alive = W::mtrue();
  fallback = W::mfalse();
  for (int e = 0; e < m.clips; ++e) {
    // The lane's e-th edge that may cut (a zero-length edge past its last,
    // which keeps every vertex: dc = +-0 >= 0).
    const M valid = W::lti(W::set1i(e), ncap);
    const I k0 = W::selecti(valid, W::andi(W::srli(packed, 4 * e), W::set1i(15)), zeroi);
    I k1 = W::addi(k0, onei);
    k1 = W::selecti(W::mand(valid, W::mnot(W::eqi(k1, nb))), k1, zeroi);
    F e0x = W::load(kb.bx[0]), e0y = W::load(kb.by[0]), e1x = e0x, e1y = e0y;
    for (int s = 1; s < m.nb_max; ++s) {
      const M a = W::eqi(k0, W::set1i(s)), c = W::eqi(k1, W::set1i(s));
      const F vx = W::load(kb.bx[s]), vy = W::load(kb.by[s]);
      e0x = W::select(a, vx, e0x);
      e0y = W::select(a, vy, e0y);
      e1x = W::select(c, vx, e1x);
      e1y = W::select(c, vy, e1y);
    }
    const F exx = e1x - e0x, exy = e1y - e0y;
    // dc = cross(e, v - e0) for every slot, and the two crossings of each
    // lane: exit (in -> out) and entry (out -> in), on the edge (s-1, s).
    F xcx = zero, xcy = zero, xnx = zero, xny = zero, xdc = one, xdn = -one;
    F ncx = zero, ncy = zero, nnx = zero, nny = zero, ndc = one, ndn = -one, nlab = zero;
    M seen = W::mfalse(), multi = W::mfalse(), r1 = W::mfalse(), exprev = W::mfalse();
    M anyin = W::mfalse(), allin = W::mtrue();
    const F x0 = W::load(kb.x[0]), y0 = W::load(kb.y[0]);
    const F d0 = exx * (y0 - e0y) - exy * (x0 - e0x);
    W::store(kb.dc[0], d0);
    const M in0 = W::ge(d0, zero);
    F vx = x0, vy = y0, d = d0, lab = W::load(kb.lb[0]);
    M in = in0;
    for (int s = 1; s <= C; ++s) {
      F wx, wy, dn;
      M inn;
      if (s < C) {
        wx = W::load(kb.x[s]);
        wy = W::load(kb.y[s]);
        dn = exx * (wy - e0y) - exy * (wx - e0x);
        W::store(kb.dc[s], dn);
        inn = W::ge(dn, zero);
      } else {
        wx = x0;
        wy = y0;
        dn = d0;
        inn = in0;
      }
      anyin = W::mor(anyin, in);
      allin = W::mand(allin, in);
      const M ex = W::mandnot(inn, in), en = W::mandnot(in, inn);
      multi = W::mor(multi, W::mand(seen, ex));
      seen = W::mor(seen, ex);
      if (s > 1) r1 = W::mor(r1, W::mand(exprev, en));  // one out slot, not across the closing edge
      exprev = ex;
      xcx = W::select(ex, vx, xcx);
      xcy = W::select(ex, vy, xcy);
      xdc = W::select(ex, d, xdc);
      xnx = W::select(ex, wx, xnx);
      xny = W::select(ex, wy, xny);
      xdn = W::select(ex, dn, xdn);
      ncx = W::select(en, vx, ncx);
      ncy = W::select(en, vy, ncy);
      ndc = W::select(en, d, ndc);
      nnx = W::select(en, wx, nnx);
      nny = W::select(en, wy, nny);
      ndn = W::select(en, dn, ndn);
      nlab = W::select(en, lab, nlab);
      vx = wx;
      vy = wy;
      d = dn;
      in = inn;
      if (s < C) lab = W::load(kb.lb[s]);
    }
    alive = W::mand(alive, anyin);  // every vertex out: the overlap is empty
    M mixed = W::mandnot(fallback, W::mandnot(allin, alive));
    if (st) {
      ++st->clips;
      st->clip_slots += C;
    }
    if (!W::any(mixed)) {
      if (st) ++st->skipped_clips;
      if (!W::any(alive)) break;
      continue;
    }
    multi = W::mand(multi, mixed);
    fallback = W::mor(fallback, multi);
    mixed = W::mandnot(multi, mixed);
    r1 = W::mand(r1, mixed);
    const M tail = W::mand(mixed, exprev);  // exit on the closing edge: X_exit goes last
    // cur + t (nxt - cur), t = dc / (dc - dn), as clip_by_edge.
    const F tx = xdc / (xdc - xdn);
    const F Xex = xcx + tx * (xnx - xcx), Xey = xcy + tx * (xny - xcy);
    const F tn = ndc / (ndc - ndn);
    const F Xnx = ncx + tn * (nnx - ncx), Xny = ncy + tn * (nny - ncy);
    // Rewrite the slots: out slots take X_en (copies, but for the entry slot),
    // the first out slot X_exit.
    M shifting = W::mfalse();
    F cx = zero, cy = zero, cL = zero, cD = zero;  // the previous slot's new value, before a shift
    const bool shifts = W::any(r1);
    M inprev = W::ge(W::load(kb.dc[C - 1]), zero), incur = W::ge(W::load(kb.dc[0]), zero);
    for (int s = 0; s < C; ++s) {
      const M innext = W::ge(W::load(kb.dc[s + 1 == C ? 0 : s + 1]), zero);
      const M out = W::mandnot(incur, mixed);
      const M en = W::mandnot(incur, innext);
      const M tgt = s == 0 ? W::mfalse() : W::mand(mixed, W::mandnot(incur, inprev));  // slot after the exit
      const F qx = W::select(out, Xnx, W::load(kb.x[s]));
      const F qy = W::select(out, Xny, W::load(kb.y[s]));
      const F qL = W::select(out, nlab, W::load(kb.lb[s]));
      const F qD = W::select(out, W::select(en, zero, one), W::load(kb.dup[s]));
      if (!shifts) {
        W::store(kb.x[s], W::select(tgt, Xex, qx));
        W::store(kb.y[s], W::select(tgt, Xey, qy));
        W::store(kb.lb[s], W::select(tgt, one, qL));
        W::store(kb.dup[s], W::select(tgt, zero, qD));
      } else {
        W::store(kb.x[s], W::select(tgt, Xex, W::select(shifting, cx, qx)));
        W::store(kb.y[s], W::select(tgt, Xey, W::select(shifting, cy, qy)));
        W::store(kb.lb[s], W::select(tgt, one, W::select(shifting, cL, qL)));
        W::store(kb.dup[s], W::select(tgt, zero, W::select(shifting, cD, qD)));
        // One out slot took X_exit: its X_en moves up, and so on until a copy.
        shifting = W::mor(W::mand(tgt, en), W::mandnot(W::gt(qD, zero), shifting));
        cx = qx;
        cy = qy;
        cL = qL;
        cD = qD;
      }
      inprev = incur;
      incur = innext;
    }
    if (W::any(W::mor(shifting, tail))) {
      const F ox = W::load(kb.x[0]), oy = W::load(kb.y[0]);
      W::store(kb.x[C], W::select(tail, Xex, W::select(shifting, cx, ox)));
      W::store(kb.y[C], W::select(tail, Xey, W::select(shifting, cy, oy)));
      W::store(kb.lb[C], W::select(tail, one, W::select(shifting, cL, W::load(kb.lb[0]))));
      W::store(kb.dup[C], W::select(tail, zero, W::select(shifting, cD, one)));
      ++C;
    }
  }
  if (st) ++st->batches;
  return C;
}

// Area, centroid, chord, moment, crossings (overlap_convex after the clip)
// and contact_from_overlap.
template <class W>
KernelResult<W> finish_batch(const KernelBatch<W>& kb, const KernelMeta<W>& m, int C, typename W::M alive,
                             typename W::M fallback) {
  using F = typename W::F;
  using M = typename W::M;
  KernelResult<W> r;
  const F zero = W::set1(0.0);
  // area_centroid: shoelace about slot 0.
  const F ox = W::load(kb.x[0]), oy = W::load(kb.y[0]);
  F a2 = zero, sx = zero, sy = zero;
  F px = W::load(kb.x[0]) - ox, py = W::load(kb.y[0]) - oy;
  for (int s = 0; s + 1 < C; ++s) {
    const F qx = W::load(kb.x[s + 1]) - ox, qy = W::load(kb.y[s + 1]) - oy;
    const F w = px * qy - py * qx;
    a2 = a2 + w;
    sx = sx + (px + qx) * w;
    sy = sy + (py + qy) * w;
    px = qx;
    py = qy;
  }
  const M hit = W::mandnot(fallback, W::mand(alive, W::gt(a2, zero)));
  r.hit = hit;
  r.fallback = fallback;
  r.area = W::set1(0.5) * a2;
  const F a3 = W::set1(3.0) * a2;
  r.cx = ox + sx / a3;
  r.cy = oy + sy / a3;
  // Chord and moment over the A-labelled edges, crossings where labels change.
  F chx = zero, chy = zero, mom = zero, cnt = zero;
  F p1x = zero, p1y = zero, p2x = zero, p2y = zero;
  const F half = W::set1(0.5), one = W::set1(1.0);
  for (int s = 0; s < C; ++s) {
    const int sn = s + 1 == C ? 0 : s + 1;
    const int sp = s == 0 ? C - 1 : s - 1;
    const F vx = W::load(kb.x[s]), vy = W::load(kb.y[s]);
    const F wx = W::load(kb.x[sn]), wy = W::load(kb.y[sn]);
    const F ls = W::load(kb.lb[s]);
    const M onA = W::eq(ls, zero);
    const F ex = wx - vx, ey = wy - vy;
    chx = W::select(onA, chx + ex, chx);
    chy = W::select(onA, chy + ey, chy);
    // cross(0.5 (v[kn] + v[k]), (e.y, -e.x))
    const F mx = half * (wx + vx), my = half * (wy + vy);
    mom = W::select(onA, mom + (mx * (-ex) - my * ey), mom);
    const M tr = W::neq(W::load(kb.lb[sp]), ls);
    cnt = W::select(tr, cnt + one, cnt);
    const M toA = W::mand(tr, onA), toB = W::mandnot(onA, tr);
    p1x = W::select(toA, vx, p1x);
    p1y = W::select(toA, vy, p1y);
    p2x = W::select(toB, vx, p2x);
    p2y = W::select(toB, vy, p2y);
  }
  const M two = W::eq(cnt, W::set1(2.0));
  r.chx = chx;
  r.chy = chy;
  r.moment = mom;
  r.crossings = cnt;
  r.p1x = W::select(two, p1x, r.cx - half * chx);
  r.p1y = W::select(two, p1y, r.cy - half * chy);
  r.p2x = W::select(two, p2x, r.cx + half * chx);
  r.p2y = W::select(two, p2y, r.cy + half * chy);
  // contact_from_overlap
  const F lmin = W::load(m.lmin);
  const F L = W::sqrt(chx * chx + chy * chy);
  F nx = chy, ny = -chx;
  const F L0 = W::sqrt(nx * nx + ny * ny);
  const M p0 = W::gt(L0, zero);
  const F i0 = one / L0;
  r.cnx = W::select(p0, i0 * nx, one);
  r.cny = W::select(p0, i0 * ny, zero);
  const M small = W::lt(L, lmin);
  F ux = W::load(m.cbx) - W::load(m.cax), uy = W::load(m.cby) - W::load(m.cay);
  const F d = W::sqrt(ux * ux + uy * uy);
  const M dp = W::gt(d, zero);
  const F id = one / d;
  ux = W::select(dp, id * ux, one);
  uy = W::select(dp, id * uy, zero);
  const F g = lmin - L;
  nx = W::select(small, nx + g * ux, nx);
  ny = W::select(small, ny + g * uy, ny);
  const F nl = W::sqrt(nx * nx + ny * ny);
  const M np = W::gt(nl, zero);
  const F in = one / nl;
  r.nx = W::select(np, in * nx, one);
  r.ny = W::select(np, in * ny, zero);
  r.chord = L;
  r.depth = r.area / W::select(W::gt(L, lmin), L, lmin);
  F mdx = half * (r.p1x + r.p2x), mdy = half * (r.p1y + r.p2y);
  const F fx = chy, fy = -chx;
  const F il = one / L;
  const F tx = il * chx, ty = il * chy;
  const F txf = tx * fy - ty * fx;
  const M shift = W::mand(W::gt(L, zero), W::neq(txf, zero));
  const F k = (mom - (mdx * fy - mdy * fx)) / txf;
  r.midx = W::select(shift, mdx + k * tx, mdx);
  r.midy = W::select(shift, mdy + k * ty, mdy);
  return r;
}

template <class W>
void store_batch(const KernelResult<W>& r, const KernelMeta<W>& kb, const KernelPairs& p, std::size_t first,
                 KernelOut& out) {
  constexpr int N = W::N;
  const unsigned hit = W::bits(r.hit), fb = W::bits(r.fallback);
  if (((hit | fb) & ((1u << kb.lanes) - 1u)) == 0) return;
  alignas(64) double area[N], v1[N], v2[N], v3[N], v4[N], dep[N];
  W::store(area, r.area);
  W::store(v1, out.energy ? r.cnx : r.nx);
  W::store(v2, out.energy ? r.cny : r.ny);
  W::store(v3, out.energy ? r.midx : r.cx);
  W::store(v4, out.energy ? r.midy : r.cy);
  W::store(dep, out.energy ? r.chord : r.depth);
  for (int l = 0; l < kb.lanes; ++l) {
    const std::int64_t slot = p.slot ? p.slot[first + l] : static_cast<std::int64_t>(first + l);
    if (fb >> l & 1u) {
      out.fallback[out.fallback_count++] = static_cast<std::int64_t>(first + l);
      continue;
    }
    if (!(hit >> l & 1u)) continue;
    out.hit[slot] = 1;
    out.area[slot] = area[l];
    out.nx[slot] = v1[l];
    out.ny[slot] = v2[l];
    out.px[slot] = v3[l];
    out.py[slot] = v4[l];
    out.depth[slot] = dep[l];
  }
  if (out.full) {
    KernelFull& f = *out.full;
    alignas(64) double t[19][N];
    const typename W::F fields[19] = {r.area, r.cx,  r.cy,  r.chx, r.chy,   r.moment, r.p1x, r.p1y, r.p2x, r.p2y,
                                      r.nx,   r.ny,  r.cnx, r.cny, r.depth, r.chord,  r.midx, r.midy, r.crossings};
    for (int q = 0; q < 19; ++q) W::store(t[q], fields[q]);
    double* dst[18] = {f.area, f.cx, f.cy, f.chx, f.chy, f.moment, f.p1x, f.p1y, f.p2x,
                       f.p2y, f.nx, f.ny, f.cnx, f.cny, f.depth, f.chord, f.midx, f.midy};
    for (int l = 0; l < kb.lanes; ++l) {
      const std::int64_t slot = p.slot ? p.slot[first + l] : static_cast<std::int64_t>(first + l);
      if (!(hit >> l & 1u)) continue;
      for (int q = 0; q < 18; ++q) dst[q][slot] = t[q][l];
      f.crossings[slot] = static_cast<std::int32_t>(t[18][l]);
    }
  }
}

template <class W>
void run_classify(const KernelBodies& b, const KernelPairs& p, std::uint32_t* cap, double* margin) {
  if (p.count == 0) return;
  KernelBatch<W> kb;
  KernelMeta<W> meta[2];
  stage_meta<W>(meta[0], b, p, 0, false);
  int cur = 0;
  for (std::size_t first = 0; first < p.count; first += W::N) {
    if (first + W::N < p.count) stage_meta<W>(meta[cur ^ 1], b, p, first + W::N, false);
    classify_batch<W>(kb, meta[cur], b.world, first, cap, margin);
    cur ^= 1;
  }
}

template <class W>
void run_kernel(const KernelBodies& b, const KernelPairs& p, KernelOut& out, KernelStats* st) {
  if (p.count == 0) return;
  KernelBatch<W> kb;
  KernelMeta<W> meta[2];
  stage_meta<W>(meta[0], b, p, 0, true);
  int cur = 0;
  for (std::size_t first = 0; first < p.count; first += W::N) {
    if (first + W::N < p.count) stage_meta<W>(meta[cur ^ 1], b, p, first + W::N, true);
    const KernelMeta<W>& m = meta[cur];
    typename W::M alive, fallback;
    const int C = clip_batch<W>(kb, m, b.world, alive, fallback, st);
    const KernelResult<W> r = finish_batch<W>(kb, m, C, alive, fallback);
    store_batch<W>(r, m, p, first, out);
    if (st) st->fallbacks += __builtin_popcount(W::bits(fallback) & ((1u << m.lanes) - 1u));
    cur ^= 1;
  }
}

}  // namespace
}  // namespace breccia
