// The scalar instantiation of the narrow-phase kernel (W = 1 lane): the same
// template as the AVX2 and AVX-512 units, compiled for the baseline ISA.
#include "collide/narrow_kernel_impl.hpp"

#include "collide/contact_geometry.hpp"
#include "geom/clip.hpp"
#include "geom/polygon.hpp"

namespace breccia {

// The kernel's copies of the model's constants (the ISA units see no model header).
static_assert(kKernelMaxVertices == kMaxVertices);
static_assert(kKernelSlots == kMaxOverlapVertices);
static_assert(kKernelChordMinFraction == kChordMinFraction);

void narrow_classify_scalar(const KernelBodies& b, const KernelPairs& p, std::uint32_t* cap, double* margin) {
  run_classify<simd::Scalar>(b, p, cap, margin);
}
void narrow_kernel_scalar(const KernelBodies& b, const KernelPairs& p, KernelOut& out, KernelStats* st) {
  run_kernel<simd::Scalar>(b, p, out, st);
}

}  // namespace breccia
