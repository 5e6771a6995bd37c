// Narrow phase: pairs per second per core for the scalar reference
// (pair_geometry), the kernel's scalar, AVX2 and AVX-512 instantiations, with
// the roofline beside them (docs/performance.md).
//
//   flops per pair: counted on the same pairs by bench/flop_count.hpp;
//   peak without FMA (one Zen 5 core, docs/performance.md): 118 GFLOP/s for
//   512-bit add+mul, 58.5 for 256-bit, 14.8 scalar.
#include <benchmark/benchmark.h>

#include <cstring>
#include <stdexcept>

#include "flop_count.hpp"
#include "kernel_cases.hpp"
#include "scenes.hpp"

using namespace breccia;
using namespace breccia::bench;

namespace {

constexpr double kPeakScalar = 14.8e9, kPeakAvx2 = 58.5e9, kPeakAvx512 = 118.0e9;

struct Case {
  PairSet set;
  double flops_per_pair = 0.0, hit_fraction = 0.0;
  FlopCounts counts;
};

// Counts the reference's flops over the set, and checks the counting copy
// gives the reference's bits (else the count would be of other work).
void count(Case& c) {
  const Bodies& b = c.set.bodies;
  g_flops = {};
  std::int64_t hits = 0;
  for (std::size_t k = 0; k < c.set.i.size(); ++k) {
    const int i = c.set.i[k], j = c.set.j[k];
    const auto* a = reinterpret_cast<const double*>(&b.world[b.vbegin[i]]);
    const auto* bb = reinterpret_cast<const double*>(&b.world[b.vbegin[j]]);
    // The bounding-circle test of pair_geometry (all of these pairs pass it).
    const Cd dx = Cd(b.x[j]) - Cd(b.x[i]), dy = Cd(b.y[j]) - Cd(b.y[i]), r = Cd(b.radius[i]) + Cd(b.radius[j]);
    (void)(dx * dx + dy * dy >= r * r);
    const CountedResult cr = counted_pair(a, b.vcount[i], bb, b.vcount[j], CV{b.x[i], b.y[i]}, CV{b.x[j], b.y[j]},
                                          Cd(kChordMinFraction) * Cd(std::min(b.radius[i], b.radius[j])));
    ContactGeom g;
    const bool hit = pair_geometry(b, i, j, g);
    if (hit != cr.hit || (hit && (std::memcmp(&g.area, &cr.area, 8) || std::memcmp(&g.normal.x, &cr.nx, 8) ||
                                  std::memcmp(&g.depth, &cr.depth, 8) || std::memcmp(&g.point.y, &cr.cy, 8))))
      throw std::runtime_error("flop_count.hpp no longer matches the reference");
    hits += hit;
  }
  c.counts = g_flops;
  c.flops_per_pair = static_cast<double>(g_flops.total()) / static_cast<double>(c.set.i.size());
  c.hit_fraction = static_cast<double>(hits) / static_cast<double>(c.set.i.size());
}

Case& hex_case() {
  static Case c = [] {
    Case x;
    x.set = polygon_pairs(2048, 6, 6, 5);
    count(x);
    return x;
  }();
  return c;
}

Case& mix_case() {
  static Case c = [] {
    Case x;
    x.set = polygon_pairs(2048, 5, 8, 9);
    count(x);
    return x;
  }();
  return c;
}

// The candidates of the settled peer pile that pass the bounding circles.
Case& pile_case() {
  static Case c = [] {
    Case x;
    World w = settled_peer_world(1500);
    const Bodies& b = w.bodies;
    x.set.bodies = b;
    for (const auto key : w.broad.pairs) {
      const auto i = static_cast<std::int32_t>(key >> 32), j = static_cast<std::int32_t>(key & 0xffffffffu);
      const double dx = b.x[j] - b.x[i], dy = b.y[j] - b.y[i], r = b.radius[i] + b.radius[j];
      if (dx * dx + dy * dy >= r * r) continue;
      x.set.i.push_back(i);
      x.set.j.push_back(j);
      x.set.slot.push_back(static_cast<std::int64_t>(x.set.slot.size()));
    }
    count(x);
    return x;
  }();
  return c;
}

void counters(benchmark::State& st, const Case& c, double peak) {
  const double n = static_cast<double>(c.set.i.size());
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * n));
  st.counters["flops_per_pair"] = c.flops_per_pair;
  st.counters["hit_fraction"] = c.hit_fraction;
  st.counters["GFLOPs"] = benchmark::Counter(n * c.flops_per_pair * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  st.counters["roofline_pairs_per_s"] = peak / c.flops_per_pair;
  // fraction of the roofline = (pairs/s) / roofline: shown as a rate of n / roofline
  st.counters["roofline_fraction"] =
      benchmark::Counter(n / (peak / c.flops_per_pair), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_reference(benchmark::State& st, Case& (*get)()) {
  Case& c = get();
  const Bodies& b = c.set.bodies;
  for (auto _ : st) {
    std::int64_t hits = 0;
    for (std::size_t k = 0; k < c.set.i.size(); ++k) {
      ContactGeom g;
      hits += pair_geometry(b, c.set.i[k], c.set.j[k], g);
      benchmark::DoNotOptimize(g);
    }
    benchmark::DoNotOptimize(hits);
  }
  counters(st, c, kPeakScalar);
}

void BM_kernel(benchmark::State& st, Case& (*get)(), SimdLevel level) {
  if (resolve_simd(level) != level) {
    st.SkipWithError("this CPU lacks the instruction set");
    return;
  }
  Case& c = get();
  NarrowOutput o;
  const std::size_t n = c.set.i.size();
  for (auto _ : st) {
    narrow_pairs(c.set.bodies, c.set.i.data(), c.set.j.data(), n, ContactLaw::area_depth, level, o);
    benchmark::DoNotOptimize(o.hit.data());
    benchmark::ClobberMemory();
  }
  KernelStats ks;
  narrow_pairs(c.set.bodies, c.set.i.data(), c.set.j.data(), n, ContactLaw::area_depth, level, o, nullptr, &ks);
  st.counters["slots_per_clip"] = static_cast<double>(ks.clip_slots) / static_cast<double>(ks.clips);
  st.counters["clips_skipped_pct"] = 100.0 * static_cast<double>(ks.skipped_clips) / static_cast<double>(ks.clips);
  st.counters["fallbacks"] = static_cast<double>(ks.fallbacks);
  counters(st, c, level == SimdLevel::avx512 ? kPeakAvx512 : level == SimdLevel::avx2 ? kPeakAvx2 : kPeakScalar);
}

#define NARROW_CASES(name, get)                                                                            \
  BENCHMARK_CAPTURE(BM_reference, name, get)->Repetitions(5)->ReportAggregatesOnly(true);                 \
  BENCHMARK_CAPTURE(BM_kernel, name##_scalar, get, SimdLevel::scalar)->Repetitions(5)->ReportAggregatesOnly(true); \
  BENCHMARK_CAPTURE(BM_kernel, name##_avx2, get, SimdLevel::avx2)->Repetitions(5)->ReportAggregatesOnly(true); \
  BENCHMARK_CAPTURE(BM_kernel, name##_avx512, get, SimdLevel::avx512)->Repetitions(5)->ReportAggregatesOnly(true);

NARROW_CASES(hexagons, hex_case)
NARROW_CASES(mix5to8, mix_case)
NARROW_CASES(pile1500, pile_case)

}  // namespace

BENCHMARK_MAIN();
