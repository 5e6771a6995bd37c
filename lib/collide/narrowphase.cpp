#include "collide/narrowphase.hpp"

#include <algorithm>
#include <omp.h>

#include "collide/narrow_kernel.hpp"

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
  void (*classify)(const KernelBodies&, const KernelPairs&, std::uint32_t*);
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

// Per-thread work lists, kept between calls.
struct NarrowScratch {
  std::vector<std::int32_t> i, j, bi, bj;
  std::vector<std::int64_t> slot, bslot, fallback;
  std::vector<std::uint32_t> cap, bcap;
  std::vector<std::int32_t> start;
  void clear() {
    i.clear();
    j.clear();
    slot.clear();
  }
  void push(std::int32_t pi, std::int32_t pj, std::int64_t k) {
    i.push_back(pi);
    j.push_back(pj);
    slot.push_back(k);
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

// The pairs in s (bounding circles overlap): classify, drop the separated
// ones, sort the rest by (vertices of A, edges that may cut) so that the lanes
// of a batch do the same number of clips on the same number of slots, run the
// kernel, and the scalar reference for what it hands back. The sort is done
// within windows of consecutive candidates (which touch nearby bodies), so
// that a window's polygons stay in cache however large the world.
void run_pairs(const Bodies& b, const KernelBodies& kb, const Kernels& kern, NarrowScratch& s, bool energy,
               NarrowOutput& out, KernelFull* full, KernelStats* stats) {
  const std::size_t m = s.i.size();
  if (m == 0) return;
  s.cap.resize(m);
  KernelPairs kp;
  kp.i = s.i.data();
  kp.j = s.j.data();
  kp.slot = s.slot.data();
  kp.count = m;
  kern.classify(kb, kp, s.cap.data());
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
  for (std::size_t k = 0; k < n; ++k)
    if (circles_overlap(b, i[k], j[k])) s.push(i[k], j[k], static_cast<std::int64_t>(k));
  run_pairs(b, kernel_view(b), kernels_for(resolve_simd(simd)), s, law == ContactLaw::energy_conserving, out, full,
            stats);
}

// Each thread takes a contiguous range of the candidates, drops bonded pairs
// (a merge walk of two sorted lists) and pairs whose bounding circles miss,
// and runs the rest (run_pairs). Every pair's result goes to its own slot:
// the bits depend neither on the thread count nor on the order of evaluation.
void narrow_phase(const Bodies& b, const std::vector<std::uint64_t>& pairs,
                  const std::vector<std::uint64_t>& bonded, ContactLaw law, SimdLevel simd, int threads,
                  NarrowOutput& out) {
  const auto n = static_cast<std::int64_t>(pairs.size());
  out.resize(pairs.size());
  if (n == 0) return;
  const bool energy = law == ContactLaw::energy_conserving;
  const Kernels kern = kernels_for(resolve_simd(simd));
  const KernelBodies kb = kernel_view(b);
  const int nt = std::max(1, threads);
#pragma omp parallel num_threads(nt) if (n > 1024)
  {
    static thread_local NarrowScratch s;
    const int t = omp_get_thread_num(), tn = omp_get_num_threads();
    const std::int64_t lo = n * t / tn, hi = n * (t + 1) / tn;
    s.clear();
    auto bp = std::lower_bound(bonded.begin(), bonded.end(), pairs[lo]);
    for (std::int64_t k = lo; k < hi; ++k) {
      const std::uint64_t key = pairs[k];
      while (bp != bonded.end() && *bp < key) ++bp;
      if (bp != bonded.end() && *bp == key) continue;
      const auto i = static_cast<std::int32_t>(key >> 32), j = static_cast<std::int32_t>(key & 0xffffffffu);
      if (circles_overlap(b, i, j)) s.push(i, j, k);
    }
    run_pairs(b, kb, kern, s, energy, out, nullptr, nullptr);
  }
}

}  // namespace breccia
