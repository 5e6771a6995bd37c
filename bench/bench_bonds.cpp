// Bond force and failure evaluation (bonds per second per core) over the bonds
// of the paper's series-B assembly (500 grains, ~1400 bonds) replicated to
// 1e5 bonds: the step's kernel (force/bond_kernel.hpp) at each SIMD level
// (1 scalar: the bond law called bond by bond, what the step did before the
// kernel; 2 AVX2; 3 AVX-512; the same bits).
#include <benchmark/benchmark.h>

#include "collide/narrowphase.hpp"
#include "force/bond_kernel.hpp"
#include "scenes.hpp"

using namespace breccia;
using namespace breccia::bench;

namespace {

struct BondCase {
  World w;  // bodies and bonds of the assembly
  std::vector<std::int32_t> order;  // bond indices, the assembly's bonds repeated
};

const BondCase& bond_case() {
  static const BondCase c = [] {
    BondCase x;
    BiaxialTest t = bonded_test(500);
    for (int k = 0; k < 2000; ++k) t.step();
    x.w = t.world();
    for (int rep = 0; static_cast<int>(x.order.size()) < 100000; ++rep)
      for (std::size_t k = 0; k < x.w.bonds.size(); ++k) x.order.push_back(static_cast<std::int32_t>(k));
    return x;
  }();
  return c;
}

// The assembly's bonds repeated to 1e5 (contiguous, as the kernel reads them).
const Bonds& bond_copies() {
  static const Bonds b = [] {
    const BondCase& c = bond_case();
    Bonds r;
    for (const std::int32_t k : c.order) {
#define BRECCIA_BENCH_COPY(type, name, id, doc) r.name.push_back(c.w.bonds.name[k]);
      BRECCIA_BONDS_FIELDS(BRECCIA_BENCH_COPY)
#undef BRECCIA_BENCH_COPY
    }
    return r;
  }();
  return b;
}

void BM_bond_kernel(benchmark::State& st) {
  const auto level = static_cast<SimdLevel>(st.range(0));
  if (resolve_simd(level) != level) {
    st.SkipWithError("this CPU lacks the level");
    return;
  }
  const BondCase& c = bond_case();
  const Bodies& b = c.w.bodies;
  Bonds bd = bond_copies();
  const auto n = static_cast<std::int64_t>(bd.size());
  std::vector<double> fx(n), fy(n), px(n), py(n), m(n);
  std::vector<std::uint8_t> fail(n);
  const BondKernelArgs a = bond_kernel_args(b, bd, c.w.bond_strengths.data(), fail.data(), fx.data(), fy.data(),
                                            px.data(), py.data(), m.data());
  auto* kernel = level == SimdLevel::avx512 ? bond_kernel_avx512
                 : level == SimdLevel::avx2 ? bond_kernel_avx2
                                            : bond_kernel_scalar;
  for (auto _ : st) {
    kernel(a, 0, n);
    benchmark::DoNotOptimize(fx.data());
    benchmark::DoNotOptimize(fail.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(st.iterations() * n);
  st.counters["bonds"] = static_cast<double>(n);
}

}  // namespace

BENCHMARK(BM_bond_kernel)->Arg(1)->Arg(2)->Arg(3)->Repetitions(5)->ReportAggregatesOnly(true);

BENCHMARK_MAIN();
