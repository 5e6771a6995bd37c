#include "collide/narrowphase.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <omp.h>

#include "collide/narrow_kernel.hpp"
#include "state/parallel.hpp"

namespace breccia {

void NarrowOutput::resize(std::size_t n) {
  hit.assign(n, 0);
  for (auto* v : {&area, &px, &py, &nx, &ny, &depth}) v->resize(n);
}

bool pair_geometry(const Bodies& b, std::int32_t i, std::int32_t j, ContactGeom& g) {
  const double dx = b.x[j] - b.x[i], dy = b.y[j] - b.y[i], r = b.radius[i] + b.radius[j];
  if (dx * dx + dy * dy >= r * r) return false;
  Overlap o;
  if (!overlap_convex(&b.world[b.vbegin[i]], b.vcount[i], &b.world[b.vbegin[j]], b.vcount[j], o))
    return false;
  const double lmin = kChordMinFraction * std::min(b.radius[i], b.radius[j]);
  g = contact_from_overlap(o, {b.x[i], b.y[i]}, {b.x[j], b.y[j]}, lmin);
  return true;
}

namespace {

SimdLevel cpu_best() {
  static const SimdLevel best = [] {
    __builtin_cpu_init();
    if (narrow_kernel_has_avx512() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512vl"))
      return SimdLevel::avx512;
    if (narrow_kernel_has_avx2() && __builtin_cpu_supports("avx2")) return SimdLevel::avx2;
    return SimdLevel::scalar;
  }();
  return best;
}

struct Kernels {
  void (*classify)(const KernelBodies&, const KernelPairs&, std::uint32_t*, double*);
  void (*clip)(const KernelBodies&, const KernelPairs&, KernelOut&, KernelStats*);
};

Kernels kernels_for(SimdLevel s) {
  switch (s) {
    case SimdLevel::avx512: return {narrow_classify_avx512, narrow_kernel_avx512};
    case SimdLevel::avx2: return {narrow_classify_avx2, narrow_kernel_avx2};
    default: return {narrow_classify_scalar, narrow_kernel_scalar};
  }
}

KernelBodies kernel_view(const Bodies& b) {
  KernelBodies kb;
  kb.x = b.x.data();
  kb.y = b.y.data();
  kb.radius = b.radius.data();
  kb.world = reinterpret_cast<const double*>(b.world.data());
  kb.vbegin = b.vbegin.data();
  kb.vcount = b.vcount.data();
  return kb;
}

// Per-thread work lists, kept between calls. i/j/slot/cap: the pairs whose
// bounding circles overlap, in candidate order (the first `count` entries);
// stale: the indices among them to classify (the first `stale_count`; all of
// them without a cache). The arrays only grow, so that the candidate loop
// writes every candidate's entry unconditionally and advances the counts by
// its predicates: no branch on the data (unpredictable branches were much of
// that loop's cost, ~11 % of a bonded step).
struct NarrowScratch {
  std::vector<std::int32_t> i, j, bi, bj, ci, cj;
  std::vector<std::int64_t> slot, bslot, cslot, fallback;
  std::vector<std::uint32_t> cap, bcap, ccap;
  std::vector<double> cmargin;
  std::vector<std::int32_t> start, stale;
  std::size_t count = 0, stale_count = 0;
  void clear() { count = stale_count = 0; }
  /// Room for n entries (must precede push and the candidate loop).
  void reserve(std::size_t n) {
    if (i.size() >= n) return;
    i.resize(n);
    j.resize(n);
    slot.resize(n);
    cap.resize(n);
    stale.resize(n);
  }
  void push(std::int32_t pi, std::int32_t pj, std::int64_t k, std::uint32_t c, bool classify) {
    if (classify) stale[stale_count++] = static_cast<std::int32_t>(count);
    i[count] = pi;
    j[count] = pj;
    slot[count] = k;
    cap[count] = c;
    ++count;
  }
};

void write_geometry(NarrowOutput& out, std::int64_t k, const ContactGeom& g, bool energy) {
  out.hit[k] = 1;
  out.area[k] = g.area;
  out.nx[k] = energy ? g.chord_normal.x : g.normal.x;
  out.ny[k] = energy ? g.chord_normal.y : g.normal.y;
  out.px[k] = energy ? g.mid.x : g.point.x;
  out.py[k] = energy ? g.mid.y : g.point.y;
  out.depth[k] = energy ? g.chord : g.depth;
}

inline int popcount16(std::uint32_t x) {  // (no popcnt in the baseline ISA: avoid the libgcc call)
  x = x - ((x >> 1) & 0x5555u);
  x = (x & 0x3333u) + ((x >> 2) & 0x3333u);
  x = (x + (x >> 4)) & 0x0f0fu;
  return static_cast<int>((x + (x >> 8)) & 0x1fu);
}

inline bool circles_overlap(const Bodies& b, std::int32_t i, std::int32_t j) {
  const double dx = b.x[j] - b.x[i], dy = b.y[j] - b.y[i], r = b.radius[i] + b.radius[j];
  return !(dx * dx + dy * dy >= r * r);  // the test of pair_geometry
}

// What the candidate loop reads of a body, in one place: centroid, bounding
// radius, and the two terms of the pair bound (NarrowCache): a = |dx| + |dy|
// + |dq| r and w = |dq|, so that the bound of (A, B) is a_A + a_B + 2 w_B r_A.
struct PairBody {
  double x, y, r, a, w;
};

// How far (m) a vertex of A may have moved in B's frame since the reference.
inline double pair_bound(const PairBody& A, const PairBody& B) { return A.a + B.a + 2.0 * B.w * A.r; }

// Classifies the stale pairs of s; with a cache, stores each answer and its
// clearance beyond the reference (NarrowCache).
void classify_stale(const KernelBodies& kb, const Kernels& kern, NarrowScratch& s,
                    NarrowCache* cache, const PairBody* pb) {
  const std::size_t m = s.stale_count;
  if (m == 0) return;
  const bool all = m == s.count;
  KernelPairs kp;
  if (all) {
    kp.i = s.i.data();
    kp.j = s.j.data();
    kp.slot = s.slot.data();
  } else {
    s.ci.resize(m);
    s.cj.resize(m);
    s.cslot.resize(m);
    for (std::size_t q = 0; q < m; ++q) {
      s.ci[q] = s.i[s.stale[q]];
      s.cj[q] = s.j[s.stale[q]];
      s.cslot[q] = s.slot[s.stale[q]];
    }
    kp.i = s.ci.data();
    kp.j = s.cj.data();
    kp.slot = s.cslot.data();
  }
  kp.count = m;
  s.ccap.resize(m);
  if (cache) s.cmargin.resize(m);
  kern.classify(kb, kp, s.ccap.data(), cache ? s.cmargin.data() : nullptr);
  for (std::size_t q = 0; q < m; ++q) {
    const std::int32_t at = s.stale[q];
    s.cap[at] = s.ccap[q];
    if (!cache) continue;
    const PairBody& A = pb[s.i[at]];
    const PairBody& B = pb[s.j[at]];
    const auto k = static_cast<std::size_t>(s.slot[at]);
    cache->cap[k] = s.ccap[q];
    cache->margin[k] = std::min(s.cmargin[q], 0.25 * std::min(A.r, B.r)) - pair_bound(A, B);
  }
}

// The pairs in s (bounding circles overlap, classified): drop the separated
// ones, sort the rest by (vertices of A, edges that may cut) so that the lanes
// of a batch do the same number of clips on the same number of slots, run the
// kernel, and the scalar reference for what it hands back. The sort is done
// within windows of consecutive candidates (which touch nearby bodies), so
// that a window's polygons stay in cache however large the world.
void run_pairs(const Bodies& b, const KernelBodies& kb, const Kernels& kern, NarrowScratch& s, bool energy,
               NarrowOutput& out, KernelFull* full, KernelStats* stats) {
  const std::size_t m = s.count;
  if (m == 0) return;
  KernelPairs kp;
  constexpr int kKeys = 17 * 17;
  constexpr std::size_t kWindow = 4096;
  auto key = [&](std::size_t q) { return b.vcount[s.i[q]] * 17 + popcount16(s.cap[q]); };
  const std::size_t wmax = std::min(m, kWindow);
  s.bi.resize(wmax);
  s.bj.resize(wmax);
  s.bslot.resize(wmax);
  s.bcap.resize(wmax);
  s.fallback.resize(wmax);
  for (std::size_t w0 = 0; w0 < m; w0 += kWindow) {
    const std::size_t w1 = std::min(m, w0 + kWindow);
    s.start.assign(kKeys + 1, 0);
    for (std::size_t q = w0; q < w1; ++q)
      if (s.cap[q] != kSeparated) ++s.start[key(q) + 1];
    for (int q = 0; q < kKeys; ++q) s.start[q + 1] += s.start[q];
    const auto live = static_cast<std::size_t>(s.start[kKeys]);
    if (live == 0) continue;
    for (std::size_t q = w0; q < w1; ++q) {
      if (s.cap[q] == kSeparated) continue;
      const std::int32_t at = s.start[key(q)]++;
      s.bi[at] = s.i[q];
      s.bj[at] = s.j[q];
      s.bslot[at] = s.slot[q];
      s.bcap[at] = s.cap[q];
    }
    kp.i = s.bi.data();
    kp.j = s.bj.data();
    kp.slot = s.bslot.data();
    kp.cap = s.bcap.data();
    kp.count = live;
    KernelOut ko;
    ko.hit = out.hit.data();
    ko.area = out.area.data();
    ko.px = out.px.data();
    ko.py = out.py.data();
    ko.nx = out.nx.data();
    ko.ny = out.ny.data();
    ko.depth = out.depth.data();
    ko.energy = energy;
    ko.fallback = s.fallback.data();
    ko.full = full;
    kern.clip(kb, kp, ko, stats);
    for (std::size_t q = 0; q < ko.fallback_count; ++q) {
      const auto at = static_cast<std::size_t>(s.fallback[q]);
      const std::int64_t k = s.bslot[at];
      ContactGeom g;
      if (!pair_geometry(b, s.bi[at], s.bj[at], g)) continue;
      write_geometry(out, k, g, energy);
      if (full) {
        // The fallback's fields for the tests (overlap fields from the reference).
        Overlap o;
        overlap_convex(&b.world[b.vbegin[s.bi[at]]], b.vcount[s.bi[at]], &b.world[b.vbegin[s.bj[at]]],
                       b.vcount[s.bj[at]], o);
        const double v[18] = {o.area,  o.centroid.x, o.centroid.y, o.chord.x, o.chord.y, o.moment,
                              o.p1.x,  o.p1.y,      o.p2.x,      o.p2.y,    g.normal.x, g.normal.y,
                              g.chord_normal.x, g.chord_normal.y, g.depth, g.chord, g.mid.x, g.mid.y};
        double* dst[18] = {full->area, full->cx, full->cy, full->chx, full->chy, full->moment, full->p1x,
                           full->p1y, full->p2x, full->p2y, full->nx, full->ny, full->cnx, full->cny,
                           full->depth, full->chord, full->midx, full->midy};
        for (int f = 0; f < 18; ++f) dst[f][k] = v[f];
        full->crossings[k] = o.crossings;
      }
    }
  }
}

}  // namespace

SimdLevel resolve_simd(SimdLevel requested) {
  const SimdLevel best = cpu_best();
  if (requested == SimdLevel::automatic) return best;
  if (requested == SimdLevel::scalar) return SimdLevel::scalar;
  // A level the CPU (or this build) lacks runs the best one it has.
  return static_cast<std::uint8_t>(requested) <= static_cast<std::uint8_t>(best) ? requested : best;
}

const char* simd_name(SimdLevel s) {
  switch (s) {
    case SimdLevel::automatic: return "auto";
    case SimdLevel::scalar: return "scalar";
    case SimdLevel::avx2: return "avx2";
    case SimdLevel::avx512: return "avx512";
  }
  return "?";
}

void narrow_pairs(const Bodies& b, const std::int32_t* i, const std::int32_t* j, std::size_t n, ContactLaw law,
                  SimdLevel simd, NarrowOutput& out, KernelFull* full, KernelStats* stats) {
  out.resize(n);
  static thread_local NarrowScratch s;
  s.clear();
  s.reserve(n);
  for (std::size_t k = 0; k < n; ++k)
    if (circles_overlap(b, i[k], j[k])) s.push(i[k], j[k], static_cast<std::int64_t>(k), 0, true);
  const KernelBodies kb = kernel_view(b);
  const Kernels kern = kernels_for(resolve_simd(simd));
  classify_stale(kb, kern, s, nullptr, nullptr);
  run_pairs(b, kb, kern, s, law == ContactLaw::energy_conserving, out, full, stats);
}

namespace {

// A new reference configuration: every pair is classified afresh.
void reset_cache(NarrowCache& c, const Bodies& b, const std::vector<std::uint64_t>& pairs, std::uint64_t version) {
  c.rx = b.x;
  c.ry = b.y;
  c.rqc = b.qc;
  c.rqs = b.qs;
  c.cap.assign(pairs.size(), 0);
  c.margin.assign(pairs.size(), std::numeric_limits<double>::quiet_NaN());
  c.keys = pairs;
  c.list_version = version;
  c.renew = false;
  c.active_limit = -1.0;  // (the displacements are measured from the new reference)
}

// A new candidate list under the same reference: a pair in both lists keeps
// its classification and margin (each depends on the pair and the reference
// alone), a new pair is classified at this call. Without this, every
// broad-phase rebuild (and every broken bond) cost a step that classified
// every pair.
void carry_cache(NarrowCache& c, const std::vector<std::uint64_t>& pairs, std::uint64_t version) {
  std::vector<std::uint32_t> cap(pairs.size(), 0);
  std::vector<double> margin(pairs.size(), std::numeric_limits<double>::quiet_NaN());
  std::size_t o = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    while (o < c.keys.size() && c.keys[o] < pairs[k]) ++o;
    if (o < c.keys.size() && c.keys[o] == pairs[k]) {
      cap[k] = c.cap[o];
      margin[k] = c.margin[o];
    }
  }
  c.cap.swap(cap);
  c.margin.swap(margin);
  c.keys = pairs;
  c.list_version = version;
  c.active_limit = -1.0;  // (the scanned list holds indices into the old list)
}

// The largest pair bound of this step, D >= pair_bound(A, B) for every pair:
// pair_bound's operations on the largest a, w and r, in its order (rounding
// is monotone, so the inequality holds in floating point too).
struct BoundScale {
  double d = 0.0, r_mean = 0.0;
};
BoundScale bound_scale(const std::vector<PairBody>& pb) {
  double amax = 0.0, wmax = 0.0, rmax = 0.0, rsum = 0.0;
  for (const PairBody& p : pb) {
    amax = std::max(amax, p.a);
    wmax = std::max(wmax, p.w);
    rmax = std::max(rmax, p.r);
    rsum += p.r;
  }
  return {amax + amax + 2.0 * wmax * rmax, pb.empty() ? 0.0 : rsum / static_cast<double>(pb.size())};
}

// The scanned list (NarrowCache::active) for a limit of D + kDormantSlack
// mean radii: rebuilt when D passes it. Measured on the series-B assembly in
// shearing: 0.02 rebuilds it about every 60 steps and leaves a third of the
// candidates dormant (bench_step's counters); 0.005 and 0.05 measured no better.
constexpr double kDormantSlack = 0.02;

void build_active(NarrowCache& c, const std::uint64_t* key, std::size_t n, const PairBody* pb, BoundScale bs) {
  const double limit = bs.d + kDormantSlack * bs.r_mean;
  c.active.clear();
  c.dormant_reused = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::int32_t>(key[k] >> 32), j = static_cast<std::int32_t>(key[k] & 0xffffffffu);
    const PairBody& A = pb[i];
    const PairBody& B = pb[j];
    const double dx = B.x - A.x, dy = B.y - A.y, r = A.r + B.r, d2 = dx * dx + dy * dy;
    // (NaN margins, never classified, compare false: scanned)
    const bool separated = c.cap[k] == kSeparated && c.margin[k] > limit;
    // Apart by more than either body can travel before D passes the limit
    // (since the build: a_now + a_build each), with room for rounding.
    const double g = r + limit + bs.d + 1e-9 * r;
    const bool apart = d2 > g * g;
    if (separated || apart) {
      c.dormant_reused += separated && !(d2 >= r * r);
      continue;
    }
    c.active.push_back(static_cast<std::uint32_t>(k));
  }
  c.active_limit = limit;
  c.calls_since_build = 0;
  ++c.active_builds;
}

// Whether this call scans the list (built or rebuilt here when needed). In a
// lively scene (a pile settling) D passes the limit within a few steps, and
// a build every step costs more than it saves: the list is then left for
// kFullScans calls, every candidate scanned as without it.
constexpr int kMinCallsPerBuild = 4, kFullScans = 64;

bool update_active(NarrowCache& c, const std::vector<std::uint64_t>& pairs, const std::vector<PairBody>& pb) {
  if (c.full_scans_left > 0) {
    if (--c.full_scans_left == 0) c.active_limit = -1.0;
    return false;
  }
  const BoundScale bs = bound_scale(pb);
  if (c.active_limit >= 0.0 && bs.d <= c.active_limit) {
    ++c.calls_since_build;
    return true;
  }
  if (c.active_limit >= 0.0 && c.calls_since_build < kMinCallsPerBuild) {
    c.full_scans_left = kFullScans;
    return false;
  }
  build_active(c, pairs.data(), pairs.size(), pb.data(), bs);
  return true;
}

// This step's per-body data; with a cache, the displacement from its
// reference. False when some body has turned so far (more than ~3 deg) from
// the reference that a new reference pays.
bool stage_bodies(std::vector<PairBody>& pb, const NarrowCache* c, const Bodies& b, int threads) {
  const auto n = static_cast<std::int64_t>(b.size());
  pb.resize(b.size());
  PairBody* out = pb.data();
  const double *x = b.x.data(), *y = b.y.data(), *r = b.radius.data(), *qc = b.qc.data(), *qs = b.qs.data();
  if (!c) {
    for (std::int64_t i = 0; i < n; ++i) out[i] = {x[i], y[i], r[i], 0.0, 0.0};
    return true;
  }
  const double *rx = c->rx.data(), *ry = c->ry.data(), *rqc = c->rqc.data(), *rqs = c->rqs.data();
  return !parallel_any(n, threads, kParallelBroad, [&](std::int64_t i) {
    const double dtr = std::fabs(x[i] - rx[i]) + std::fabs(y[i] - ry[i]);
    const double drot = std::fabs(qc[i] - rqc[i]) + std::fabs(qs[i] - rqs[i]);
    out[i] = {x[i], y[i], r[i], dtr + drot * r[i], drot};
    return !(drot < 0.05);
  });
}

// The candidate loop over keys [lo, hi) (of list[lo, hi), when a list of
// the scanned candidates is given): keeps the pairs whose bounding
// circles overlap (the test of pair_geometry), less those whose cached
// classification still holds and says separated, and marks the ones to
// classify. Written without branches on the data (see NarrowScratch): every
// candidate's entry is written and the counts advance by the predicates.
// Returns the number of pairs that reused their classification.
template <bool kCache>
std::int64_t scan_candidates(const std::uint64_t* key, const std::uint32_t* list, std::int64_t lo, std::int64_t hi,
                             const PairBody* pb, const std::uint32_t* ccap, const double* cmargin, NarrowScratch& s) {
  std::int32_t* I = s.i.data();
  std::int32_t* J = s.j.data();
  std::int64_t* slot = s.slot.data();
  std::uint32_t* cap = s.cap.data();
  std::int32_t* stale = s.stale.data();
  std::size_t n = 0, ns = 0;
  std::int64_t reused = 0;
  for (std::int64_t q = lo; q < hi; ++q) {
    const std::int64_t k = list ? list[q] : q;
    const auto i = static_cast<std::int32_t>(key[k] >> 32), j = static_cast<std::int32_t>(key[k] & 0xffffffffu);
    const PairBody& A = pb[i];
    const PairBody& B = pb[j];
    const double dx = B.x - A.x, dy = B.y - A.y, r = A.r + B.r;
    const bool overlap = !(dx * dx + dy * dy >= r * r);
    bool reuse = false;  // (false for a NaN margin: never classified)
    std::uint32_t c = 0;
    if constexpr (kCache) {
      reuse = pair_bound(A, B) < cmargin[k];
      c = reuse ? ccap[k] : 0u;
    }
    const bool classify = overlap & !reuse;
    const bool keep = classify | (overlap & reuse & (c != kSeparated));
    I[n] = i;
    J[n] = j;
    slot[n] = k;
    cap[n] = c;
    stale[ns] = static_cast<std::int32_t>(n);
    ns += classify;
    n += keep;
    reused += overlap & reuse;
  }
  s.count = n;
  s.stale_count = ns;
  return reused;
}

// Each thread takes a contiguous range of the candidates, drops bonded pairs
// (a merge walk of two sorted lists, when a bonded list is given), pairs whose
// bounding circles miss and pairs whose cached classification still holds and
// says separated, classifies the stale ones and runs the rest (run_pairs).
// Every pair's result goes to its own slot: the bits depend neither on the
// thread count nor on the order of evaluation.
void narrow_core(const Bodies& b, const std::vector<std::uint64_t>& pairs, const std::vector<std::uint64_t>* bonded,
                 ContactLaw law, SimdLevel simd, int threads, NarrowOutput& out, NarrowCache* cache,
                 std::uint64_t version) {
  const auto n = static_cast<std::int64_t>(pairs.size());
  out.resize(pairs.size());
  if (n == 0) return;
  const bool energy = law == ContactLaw::energy_conserving;
  const Kernels kern = kernels_for(resolve_simd(simd));
  const KernelBodies kb = kernel_view(b);
  const int nt = std::max(1, threads);
  static thread_local std::vector<PairBody> t_bodies;  // (per calling thread: worlds step in parallel)
  bool use_list = false;
  if (cache) {
    // A new reference when the list changed, when bodies turned too far, or
    // when a quarter of the pairs had to be classified last step (their
    // clearances used up): one step that classifies everything.
    const bool same_bodies = cache->rx.size() == b.size() && cache->keys.size() == cache->cap.size();
    if (same_bodies && !cache->renew && cache->list_version != version) carry_cache(*cache, pairs, version);
    if (!same_bodies || cache->list_version != version || cache->cap.size() != pairs.size() || cache->renew)
      reset_cache(*cache, b, pairs, version);
    if (!stage_bodies(t_bodies, cache, b, nt)) {
      reset_cache(*cache, b, pairs, version);
      stage_bodies(t_bodies, cache, b, nt);
    }
    use_list = update_active(*cache, pairs, t_bodies);
  } else {
    stage_bodies(t_bodies, nullptr, b, nt);
  }
  const PairBody* pb = t_bodies.data();
  const std::uint64_t* key = pairs.data();
  // With a cache, only the list's candidates are scanned (the others would be
  // dropped by the scan: the same pairs reach the kernel in the same order).
  const std::uint32_t* list = use_list ? cache->active.data() : nullptr;
  const std::int64_t scanned = use_list ? static_cast<std::int64_t>(cache->active.size()) : n;
  std::uint32_t* ccap = cache ? cache->cap.data() : nullptr;
  const double* cmargin = cache ? cache->margin.data() : nullptr;
  static thread_local std::vector<std::int64_t> t_counts;  // classified, reused per thread (summed below)
  t_counts.assign(2 * static_cast<std::size_t>(nt), 0);
  std::int64_t* counts = t_counts.data();
  parallel_region(nt, scanned > kParallelItems, [&](int t, int tn) {
    static thread_local NarrowScratch s;
    std::int64_t reused = 0;
    const std::int64_t lo = scanned * t / tn, hi = scanned * (t + 1) / tn;
    s.clear();
    s.reserve(static_cast<std::size_t>(hi - lo));
    if (bonded) {
      // (Bonded exclusion, for the overload that takes the bonded list: a
      // merge walk of two sorted lists; the step forms its list without them.)
      auto bp = std::lower_bound(bonded->begin(), bonded->end(), key[lo]);
      for (std::int64_t k = lo; k < hi; ++k) {
        while (bp != bonded->end() && *bp < key[k]) ++bp;
        if (bp != bonded->end() && *bp == key[k]) continue;
        const auto i = static_cast<std::int32_t>(key[k] >> 32), j = static_cast<std::int32_t>(key[k] & 0xffffffffu);
        if (circles_overlap(b, i, j)) s.push(i, j, k, 0, true);
      }
    } else if (ccap) {
      reused = scan_candidates<true>(key, list, lo, hi, pb, ccap, cmargin, s);
    } else {
      scan_candidates<false>(key, nullptr, lo, hi, pb, nullptr, nullptr, s);
    }
    counts[2 * t] = static_cast<std::int64_t>(s.stale_count);
    counts[2 * t + 1] = reused;
    classify_stale(kb, kern, s, cache, pb);
    run_pairs(b, kb, kern, s, energy, out, nullptr, nullptr);
  });
  std::int64_t classified = 0, reused = use_list ? cache->dormant_reused : 0;
  for (int t = 0; t < nt; ++t) {
    classified += counts[2 * t];
    reused += counts[2 * t + 1];
  }
  if (cache) {
    cache->renew = reused > 0 && 4 * classified > classified + reused;
    cache->classified = classified;
    cache->reused = reused;
    cache->classified_total += classified;
    cache->reused_total += reused;
  }
}

}  // namespace

void narrow_phase(const Bodies& b, const std::vector<std::uint64_t>& pairs,
                  const std::vector<std::uint64_t>& bonded, ContactLaw law, SimdLevel simd, int threads,
                  NarrowOutput& out) {
  narrow_core(b, pairs, &bonded, law, simd, threads, out, nullptr, 0);
}

void narrow_phase(const Bodies& b, const std::vector<std::uint64_t>& pairs, ContactLaw law, SimdLevel simd,
                  int threads, NarrowOutput& out, NarrowCache* cache, std::uint64_t list_version) {
  narrow_core(b, pairs, nullptr, law, simd, threads, out, cache, list_version);
}

}  // namespace breccia
