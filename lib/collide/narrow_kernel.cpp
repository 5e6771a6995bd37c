// The scalar instantiation of the narrow-phase kernel (W = 1 lane): the same
// template as the AVX2 and AVX-512 units, compiled for the baseline ISA.
#include "collide/narrow_kernel_impl.hpp"

namespace breccia {

void narrow_classify_scalar(const KernelBodies& b, const KernelPairs& p, std::uint32_t* cap) {
  run_classify<simd::Scalar>(b, p, cap);
}
void narrow_kernel_scalar(const KernelBodies& b, const KernelPairs& p, KernelOut& out, KernelStats* st) {
  run_kernel<simd::Scalar>(b, p, out, st);
}

}  // namespace breccia
