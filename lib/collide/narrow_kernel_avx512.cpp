// The AVX-512 instantiation of the narrow-phase kernel (8 lanes of double).
// Compiled with -mavx512f -mavx512dq -mavx512vl -mno-fma (CMakeLists.txt).
// GCC 12 reports its own intrinsics' _mm*_undefined_pd() as maybe uninitialized.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "collide/narrow_kernel_impl.hpp"

// clang ties AVX-512F to FMA (-mno-fma would switch AVX-512 off), so under
// clang FMA stays available: -ffp-contract=off still forbids contraction and
// the kernel calls no FMA intrinsic, so no fused operation can appear.
#if !defined(__AVX512F__) || (defined(__FMA__) && !defined(__clang__))
#error "narrow_kernel_avx512.cpp must be compiled with -mavx512f (and -mno-fma under GCC)"
#endif

namespace breccia {

void narrow_classify_avx512(const KernelBodies& b, const KernelPairs& p, std::uint32_t* cap, double* margin) {
  run_classify<simd::Avx512>(b, p, cap, margin);
}
void narrow_kernel_avx512(const KernelBodies& b, const KernelPairs& p, KernelOut& out, KernelStats* st) {
  run_kernel<simd::Avx512>(b, p, out, st);
}
bool narrow_kernel_has_avx512() { return true; }

}  // namespace breccia
