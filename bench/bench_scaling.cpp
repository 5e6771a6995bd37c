// Time per step against the body count N = 1e3 .. 1e6 (docs/performance.md):
// dense packings generated directly on a lattice with slight overlaps
// (bench/scenes.hpp lattice_world) inside walls, 1 thread.
// Reports the memory of the state and of the step's work arrays per body and
// per contact. bench/report.py fits the log-log slope and draws the plot.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <memory>

#include "scenes.hpp"

using namespace breccia;
using namespace breccia::bench;

namespace {

template <class T>
double bytes(const std::vector<T>& v) {
  return static_cast<double>(v.capacity() * sizeof(T));
}

// Resident memory of the process, bytes (/proc/self/statm).
double rss() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * 4096.0;
}

struct Sized {
  std::unique_ptr<World> w;
  double rss_bytes = 0.0;
};

Sized& world(int n) {
  static std::map<int, Sized> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  cache.clear();  // one size at a time (1e6 bodies take ~1 GB)
  const double before = rss();
  Sized s;
  s.w = std::make_unique<World>(lattice_world(n));
  s.w->config.threads = 1;
  step_world(*s.w, 30);
  s.rss_bytes = rss() - before;
  return cache.emplace(n, std::move(s)).first->second;
}

void BM_step_N(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  Sized& s = world(n);
  World& w = *s.w;
  const auto r0 = w.broad.rebuilds;
  for (auto _ : st) step_world(w);
  const double steps = static_cast<double>(st.iterations());
  const Bodies& b = w.bodies;
  const double body_bytes = bytes(b.x) + bytes(b.y) + bytes(b.qc) + bytes(b.qs) + bytes(b.theta) + bytes(b.vx) +
                            bytes(b.vy) + bytes(b.w) + bytes(b.fx) + bytes(b.fy) + bytes(b.tq) + bytes(b.ex) +
                            bytes(b.ey) + bytes(b.et) + bytes(b.mass) + bytes(b.inv_mass) + bytes(b.inertia) +
                            bytes(b.inv_inertia) + bytes(b.area) + bytes(b.radius) + bytes(b.material) +
                            bytes(b.base) + bytes(b.vbegin) + bytes(b.vcount) + bytes(b.local) + bytes(b.world);
  const Contacts& c = w.contacts;
  const double contact_bytes = bytes(c.key) + bytes(c.i) + bytes(c.j) + bytes(c.ft) + bytes(c.fn) + bytes(c.nx) +
                               bytes(c.ny) + bytes(c.px) + bytes(c.py) + bytes(c.depth) + bytes(c.area);
  const auto& nr = w.scratch.narrow;
  const double pair_bytes = bytes(w.broad.pairs) + bytes(nr.hit) + bytes(nr.area) + bytes(nr.px) + bytes(nr.py) +
                            bytes(nr.nx) + bytes(nr.ny) + bytes(nr.depth);
  const double nb = static_cast<double>(n), nc = static_cast<double>(c.size());
  st.SetItemsProcessed(st.iterations());
  st.counters["N"] = nb;
  st.counters["contacts_per_body"] = nc / nb;
  st.counters["candidates_per_body"] = static_cast<double>(w.broad.pairs.size()) / nb;
  st.counters["rebuilds_per_step"] = static_cast<double>(w.broad.rebuilds - r0) / steps;
  st.counters["body_bytes_per_body"] = body_bytes / nb;
  st.counters["contact_bytes_per_contact"] = contact_bytes / std::max(1.0, nc);
  st.counters["candidate_bytes_per_body"] = pair_bytes / nb;
  st.counters["rss_bytes_per_body"] = s.rss_bytes / nb;
  st.counters["ns_per_body_step"] = benchmark::Counter(nb * 1e-9, benchmark::Counter::kIsIterationInvariantRate |
                                                                      benchmark::Counter::kInvert);
}

// Two threads against one on a large assembly (wall time): the speed-up
// target of docs/performance.md.
void BM_step_threads(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  World& w = *world(n).w;
  w.config.threads = static_cast<int>(st.range(1));
  for (auto _ : st) step_world(w);
  w.config.threads = 1;
  st.SetItemsProcessed(st.iterations());
  st.counters["N"] = n;
  st.counters["threads"] = static_cast<double>(st.range(1));
}

}  // namespace

// The same simulated interval for every N: 30 steps of relaxation, then 3
// repetitions of 10 steps (medians reported); CPU time of the process.
BENCHMARK(BM_step_N)->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000)->Iterations(10)->Repetitions(3)
    ->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_step_threads)->Args({100000, 1})->Args({100000, 2})->Iterations(10)->Repetitions(3)
    ->ReportAggregatesOnly(true)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
