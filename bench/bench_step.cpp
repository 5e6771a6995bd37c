// The full step on 1 and 2 threads (docs/performance.md): the dense peer
// pile (1500 polygons, settled) and the paper's series-B assembly (500 grains
// split into ~1500 bonded sub-particles, compacted at 1 MPa, then sheared).
// Wall-clock time (threads), median of 5 repetitions; steps/s is
// items_per_second. bench/report.py derives the speed-up and the efficiency.
#include <benchmark/benchmark.h>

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

}  // namespace

// simd: 0 auto, 1 scalar, 2 avx2, 3 avx512
BENCHMARK(BM_step_pile1500)->ArgsProduct({{1, 2}, {0}})->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_step_pile1500)->ArgsProduct({{1}, {1, 2}})->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_step_bonded1500)->Arg(1)->Arg(2)->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);

BENCHMARK_MAIN();
