// The AVX2 instantiation of the narrow-phase kernel (4 lanes of double).
// Compiled with -mavx2 -mno-fma (CMakeLists.txt): no fused multiply-add.
// GCC 12 reports its own intrinsics' _mm*_undefined_pd() as maybe uninitialized.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "collide/narrow_kernel_impl.hpp"

#if !defined(__AVX2__) || defined(__AVX512F__) || defined(__FMA__)
#error "narrow_kernel_avx2.cpp must be compiled with -mavx2 -mno-fma and without AVX-512"
#endif

namespace breccia {

void narrow_classify_avx2(const KernelBodies& b, const KernelPairs& p, std::uint32_t* cap, double* margin) {
  run_classify<simd::Avx2>(b, p, cap, margin);
}
void narrow_kernel_avx2(const KernelBodies& b, const KernelPairs& p, KernelOut& out, KernelStats* st) {
  run_kernel<simd::Avx2>(b, p, out, st);
}
bool narrow_kernel_has_avx2() { return true; }

}  // namespace breccia
