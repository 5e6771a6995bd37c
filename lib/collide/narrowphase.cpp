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

using KernelFn = void (*)(const KernelBodies&, const KernelPairs&, KernelOut&, KernelStats*);

KernelFn kernel_for(SimdLevel s) {
  switch (s) {
    case SimdLevel::avx512: return narrow_kernel_avx512;
    case SimdLevel::avx2: return narrow_kernel_avx2;
    default: return narrow_kernel_scalar;
  }
}

// Per-thread work lists, kept between calls.
struct NarrowScratch {
  std::vector<std::int32_t> i, j, bi, bj;
  std::vector<std::int64_t> slot, bslot, fallback;
  std::vector<std::uint16_t> key;
  std::vector<std::int32_t> start;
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

// Each thread takes a contiguous range of the candidates: drops bonded pairs
// (a merge walk of two sorted lists) and pairs whose bounding circles miss
// (the test of pair_geometry, same operations), sorts the rest by (vertex
// count of A, of B) so that the lanes of a batch clip alike, and runs the
// kernel. Every pair's result goes to its own slot: the bits depend neither
// on the thread count nor on the order of evaluation.
void narrow_phase(const Bodies& b, const std::vector<std::uint64_t>& pairs,
                  const std::vector<std::uint64_t>& bonded, ContactLaw law, SimdLevel simd, int threads,
                  NarrowOutput& out) {
  const auto n = static_cast<std::int64_t>(pairs.size());
  out.resize(pairs.size());
  if (n == 0) return;
  const bool energy = law == ContactLaw::energy_conserving;
  const KernelFn kernel = kernel_for(resolve_simd(simd));
  KernelBodies kb;
  kb.x = b.x.data();
  kb.y = b.y.data();
  kb.radius = b.radius.data();
  kb.world = reinterpret_cast<const double*>(b.world.data());
  kb.vbegin = b.vbegin.data();
  kb.vcount = b.vcount.data();
  const int nt = std::max(1, threads);
#pragma omp parallel num_threads(nt) if (n > 1024)
  {
    static thread_local NarrowScratch s;
    const int t = omp_get_thread_num(), tn = omp_get_num_threads();
    const std::int64_t lo = n * t / tn, hi = n * (t + 1) / tn;
    s.i.clear();
    s.j.clear();
    s.slot.clear();
    s.key.clear();
    auto bp = std::lower_bound(bonded.begin(), bonded.end(), pairs[lo]);
    for (std::int64_t k = lo; k < hi; ++k) {
      const std::uint64_t key = pairs[k];
      while (bp != bonded.end() && *bp < key) ++bp;
      if (bp != bonded.end() && *bp == key) continue;
      const auto i = static_cast<std::int32_t>(key >> 32), j = static_cast<std::int32_t>(key & 0xffffffffu);
      const double dx = b.x[j] - b.x[i], dy = b.y[j] - b.y[i], r = b.radius[i] + b.radius[j];
      if (dx * dx + dy * dy >= r * r) continue;
      s.i.push_back(i);
      s.j.push_back(j);
      s.slot.push_back(k);
      s.key.push_back(static_cast<std::uint16_t>(b.vcount[i] * 17 + b.vcount[j]));
    }
    // Counting sort by (na, nb).
    const std::size_t m = s.i.size();
    s.start.assign(17 * 17 + 1, 0);
    for (const auto q : s.key) ++s.start[q + 1];
    for (int q = 0; q < 17 * 17; ++q) s.start[q + 1] += s.start[q];
    s.bi.resize(m);
    s.bj.resize(m);
    s.bslot.resize(m);
    for (std::size_t q = 0; q < m; ++q) {
      const std::int32_t at = s.start[s.key[q]]++;
      s.bi[at] = s.i[q];
      s.bj[at] = s.j[q];
      s.bslot[at] = s.slot[q];
    }
    s.fallback.resize(m);
    KernelPairs kp;
    kp.i = s.bi.data();
    kp.j = s.bj.data();
    kp.slot = s.bslot.data();
    kp.count = m;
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
    if (m > 0) kernel(kb, kp, ko, nullptr);
    // The scalar reference for the pairs the kernel handed back.
    for (std::size_t q = 0; q < ko.fallback_count; ++q) {
      const std::int64_t k = s.fallback[q];
      const std::uint64_t key = pairs[k];
      ContactGeom g;
      if (pair_geometry(b, static_cast<std::int32_t>(key >> 32), static_cast<std::int32_t>(key & 0xffffffffu), g))
        write_geometry(out, k, g, energy);
    }
  }
}

}  // namespace breccia
