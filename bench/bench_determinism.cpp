// What determinism costs (docs/performance.md): each feature that has a faster
// non-deterministic alternative, timed both ways on the settled peer pile.
//
// 1. Per-body gather in canonical order (a CSR of each body's contacts, then
//    fixed-order sums: step.cpp) against a scatter-add of each contact's force
//    onto its two bodies, with atomics on 2 threads (thread-order sums).
// 2. The narrow-phase kernel without FMA (every path the same bits) against the
//    same AVX-512 kernel compiled with FMA contraction.
#include <benchmark/benchmark.h>

#include <omp.h>

#include "collide/narrow_kernel.hpp"
#include "kernel_cases.hpp"
#include "scenes.hpp"

namespace breccia::bench {
void fma_classify_avx512(const KernelBodies& b, const KernelPairs& p, std::uint32_t* cap);
void fma_kernel_avx512(const KernelBodies& b, const KernelPairs& p, KernelOut& out);
}  // namespace breccia::bench

using namespace breccia;
using namespace breccia::bench;

namespace {

const World& pile() {
  static const World w = [] {
    World x = settled_peer_world(1500);
    step_world(x, 10);
    return x;
  }();
  return w;
}

// 1a. the canonical gather (contacts part of step.cpp's gather_and_integrate)
void BM_gather_canonical(benchmark::State& st) {
  World w = pile();
  const int threads = static_cast<int>(st.range(0));
  Bodies& b = w.bodies;
  const Contacts& c = w.contacts;
  const auto n = static_cast<std::int64_t>(b.size());
  std::vector<std::int32_t> start, items, fill;
  for (auto _ : st) {
    start.assign(n + 1, 0);
    for (std::size_t k = 0; k < c.size(); ++k) {
      ++start[c.i[k] + 1];
      ++start[c.j[k] + 1];
    }
    for (std::int64_t i = 0; i < n; ++i) start[i + 1] += start[i];
    items.resize(start[n]);
    fill.assign(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < c.size(); ++k) {
      items[fill[c.i[k]]++] = static_cast<std::int32_t>(2 * k);
      items[fill[c.j[k]]++] = static_cast<std::int32_t>(2 * k + 1);
    }
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i) {
      const Vec2 xi{b.x[i], b.y[i]};
      double fx = 0.0, fy = 0.0, tq = 0.0;
      for (std::int32_t e = start[i]; e < start[i + 1]; ++e) {
        const std::int32_t item = items[e], k = item >> 1;
        const Vec2 nrm{c.nx[k], c.ny[k]};
        Vec2 f = c.fn[k] * nrm + c.ft[k] * perp(nrm);
        if ((item & 1) == 0) f = -f;
        fx += f.x;
        fy += f.y;
        tq += cross(Vec2{c.px[k], c.py[k]} - xi, f);
      }
      b.fx[i] = fx;
      b.fy[i] = fy;
      b.tq[i] = tq;
    }
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * c.size()));
}

// 1b. scatter-add with atomics: the sums' order depends on the threads' timing
void BM_scatter_atomic(benchmark::State& st) {
  World w = pile();
  const int threads = static_cast<int>(st.range(0));
  Bodies& b = w.bodies;
  const Contacts& c = w.contacts;
  const auto n = static_cast<std::int64_t>(b.size());
  const auto nc = static_cast<std::int64_t>(c.size());
  double* fxp = b.fx.data();
  double* fyp = b.fy.data();
  double* tqp = b.tq.data();
  for (auto _ : st) {
    std::fill(b.fx.begin(), b.fx.end(), 0.0);
    std::fill(b.fy.begin(), b.fy.end(), 0.0);
    std::fill(b.tq.begin(), b.tq.end(), 0.0);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t k = 0; k < nc; ++k) {
      const std::int32_t i = c.i[k], j = c.j[k];
      const Vec2 nrm{c.nx[k], c.ny[k]}, p{c.px[k], c.py[k]};
      const Vec2 f = c.fn[k] * nrm + c.ft[k] * perp(nrm);  // on j
      const double ti = cross(p - Vec2{b.x[i], b.y[i]}, -f), tj = cross(p - Vec2{b.x[j], b.y[j]}, f);
#pragma omp atomic
      fxp[i] -= f.x;
#pragma omp atomic
      fyp[i] -= f.y;
#pragma omp atomic
      tqp[i] += ti;
#pragma omp atomic
      fxp[j] += f.x;
#pragma omp atomic
      fyp[j] += f.y;
#pragma omp atomic
      tqp[j] += tj;
    }
    benchmark::ClobberMemory();
  }
  (void)n;
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * c.size()));
}

// 2. the kernel, with and without FMA, on the hexagon mix of bench_narrow
struct Prepared {
  PairSet set;
  std::vector<std::int32_t> i, j;
  std::vector<std::int64_t> slot;
  std::vector<std::uint32_t> cap;
};

const Prepared& prepared() {
  static const Prepared p = [] {
    Prepared x;
    x.set = polygon_pairs(2048, 6, 6, 5);
    std::vector<std::uint32_t> cap(x.set.i.size());
    narrow_classify_scalar(x.set.view(), x.set.pairs(), cap.data());
    for (int c = 0; c <= 16; ++c)  // binned by edges that may cut, as narrow_phase does
      for (std::size_t k = 0; k < cap.size(); ++k)
        if (cap[k] != kSeparated && __builtin_popcount(cap[k]) == c) {
          x.i.push_back(x.set.i[k]);
          x.j.push_back(x.set.j[k]);
          x.slot.push_back(static_cast<std::int64_t>(k));
          x.cap.push_back(cap[k]);
        }
    return x;
  }();
  return p;
}

void BM_kernel_avx512(benchmark::State& st, bool fma) {
  if (resolve_simd(SimdLevel::avx512) != SimdLevel::avx512) {
    st.SkipWithError("this CPU lacks AVX-512");
    return;
  }
  const Prepared& p = prepared();
  KernelPairs kp;
  kp.i = p.i.data();
  kp.j = p.j.data();
  kp.slot = p.slot.data();
  kp.cap = p.cap.data();
  kp.count = p.i.size();
  OutSet o(p.set.i.size());
  std::vector<std::uint32_t> cap(p.set.i.size());
  const KernelBodies kb = p.set.view();
  for (auto _ : st) {
    KernelOut ko = o.view();
    if (fma) {
      fma_classify_avx512(kb, p.set.pairs(), cap.data());
      fma_kernel_avx512(kb, kp, ko);
    } else {
      narrow_classify_avx512(kb, p.set.pairs(), cap.data());
      narrow_kernel_avx512(kb, kp, ko, nullptr);
    }
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * p.set.i.size()));
}

}  // namespace

BENCHMARK(BM_gather_canonical)->Arg(1)->Arg(2)->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_scatter_atomic)->Arg(1)->Arg(2)->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(BM_kernel_avx512, no_fma, false)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK_CAPTURE(BM_kernel_avx512, fma, true)->Repetitions(5)->ReportAggregatesOnly(true);

BENCHMARK_MAIN();
