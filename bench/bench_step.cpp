// The full step on 1 and 2 threads (docs/performance.md): the dense peer
// pile (1500 polygons, settled) and the paper's series-B assembly (500 grains
// split into ~1500 bonded sub-particles, compacted at 1 MPa, then sheared).
// Wall-clock time (threads), median of 5 repetitions; steps/s is
// items_per_second. bench/report.py derives the speed-up and the efficiency.
// Also: the step without the reuse of classifications, and the narrow phase
// timed inside the step (pairs/s at each SIMD level).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "scenes.hpp"

using namespace breccia;
using namespace breccia::bench;

namespace {

const World& pile() {
  static const World w = settled_peer_world(1500);
  return w;
}

const BiaxialTest& bonded() {
  static const BiaxialTest t = [] {
    BiaxialTest x = bonded_test(500);
    x.run_stage(100000);  // compaction to 1 MPa
    for (int k = 0; k < 2000; ++k) x.step();  // into shearing
    return x;
  }();
  return t;
}

void report(benchmark::State& st, const World& w, int threads) {
  st.SetItemsProcessed(st.iterations());
  st.counters["threads"] = threads;
  st.counters["bodies"] = static_cast<double>(w.bodies.size());
  st.counters["contacts"] = static_cast<double>(w.contacts.size());
  st.counters["bonds_intact"] = static_cast<double>(w.bonds.size() - w.breaks.size());
  // The narrow phase's load: candidates, of them scanned (not dormant), with
  // overlapping bounding circles, and classified afresh this step; the
  // scanned list's builds since the scene was made.
  st.counters["candidates"] = static_cast<double>(w.scratch.live_pairs.size());
  st.counters["circles"] = static_cast<double>(w.scratch.narrow_cache.classified + w.scratch.narrow_cache.reused);
  st.counters["classified"] = static_cast<double>(w.scratch.narrow_cache.classified);
  st.counters["scanned"] = static_cast<double>(w.scratch.narrow_cache.active.size());
  st.counters["list_builds"] = static_cast<double>(w.scratch.narrow_cache.active_builds);
  st.counters["body_steps_per_s"] = benchmark::Counter(static_cast<double>(w.bodies.size()),
                                                       benchmark::Counter::kIsIterationInvariantRate);
}

void BM_step_pile1500(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0));
  World w = pile();
  w.config.threads = threads;
  w.config.simd = static_cast<SimdLevel>(st.range(1));
  for (auto _ : st) step_world(w);
  report(st, w, threads);
  st.counters["simd"] = static_cast<double>(resolve_simd(w.config.simd));
}

void BM_step_bonded1500(benchmark::State& st) {
  const int threads = static_cast<int>(st.range(0));
  BiaxialTest t = bonded();
  t.world().config.threads = threads;
  for (auto _ : st) t.step();
  report(st, t.world(), threads);
}

// The full step without the reuse of classifications (every pair classified
// every step): what that lever is worth.
void BM_step_pile1500_noreuse(benchmark::State& st) {
  World w = pile();
  w.config.reuse_classification = false;
  for (auto _ : st) step_world(w);
  report(st, w, 1);
}

// The narrow phase as it runs inside the step (with the reuse of
// classifications, which needs consecutive steps): the world steps untimed,
// and one narrow_phase call on the step's own candidates, with a cache of its
// own carried from step to step, is timed. Items: the candidates whose
// bounding circles overlap (the pairs of bench_narrow's pile case).
void BM_narrow_in_step_pile1500(benchmark::State& st) {
  World w = pile();
  w.config.simd = static_cast<SimdLevel>(st.range(0));
  NarrowCache cache;
  NarrowOutput out;
  std::int64_t pairs = 0;
  for (auto _ : st) {
    step_world(w);
    const auto t0 = std::chrono::steady_clock::now();
    narrow_phase(w.bodies, w.scratch.live_pairs, w.config.law, w.config.simd, 1, out, &cache,
                 w.scratch.live_version);
    const auto t1 = std::chrono::steady_clock::now();
    st.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    pairs += cache.classified + cache.reused;
  }
  st.SetItemsProcessed(pairs);
  st.counters["reused_fraction"] =
      static_cast<double>(cache.reused) / static_cast<double>(std::max<std::int64_t>(1, cache.reused + cache.classified));
  st.counters["simd"] = static_cast<double>(resolve_simd(w.config.simd));
}

}  // namespace

// simd: 0 auto, 1 scalar, 2 avx2, 3 avx512
BENCHMARK(BM_step_pile1500)->ArgsProduct({{1, 2}, {0}})->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_step_pile1500)->ArgsProduct({{1}, {1, 2}})->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_step_bonded1500)->Arg(1)->Arg(2)->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_step_pile1500_noreuse)->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_narrow_in_step_pile1500)->Arg(1)->Arg(2)->Arg(3)->UseManualTime()->Iterations(2000)->Repetitions(5)
    ->ReportAggregatesOnly(true);

BENCHMARK_MAIN();
