// bench_determinism only: the narrow-phase kernel compiled for AVX-512 *with*
// fused multiply-add contraction (-mfma -ffp-contract=fast, set in
// bench/CMakeLists.txt). Its bits differ from the scalar path's, so the
// library never uses it; it measures what the no-FMA rule costs.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "collide/narrow_kernel_impl.hpp"

#if !defined(__AVX512F__) || !defined(__FMA__)
#error "fma_kernel_avx512.cpp is compiled with -mavx512f -mfma -ffp-contract=fast"
#endif

namespace breccia::bench {

void fma_classify_avx512(const KernelBodies& b, const KernelPairs& p, std::uint32_t* cap) {
  run_classify<simd::Avx512>(b, p, cap, nullptr);
}
void fma_kernel_avx512(const KernelBodies& b, const KernelPairs& p, KernelOut& out) {
  run_kernel<simd::Avx512>(b, p, out, nullptr);
}

}  // namespace breccia::bench
