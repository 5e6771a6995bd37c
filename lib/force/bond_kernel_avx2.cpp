// The AVX2 instantiation of the bond kernel (4 lanes, -mavx2 -mno-fma; CMakeLists.txt).
#include <cmath>
#include <cstdint>

#include "force/bond_kernel.hpp"

namespace {
#include "force/bond_kernel_impl.hpp"
}  // namespace

#if !defined(__AVX2__) || defined(__AVX512F__) || defined(__FMA__)
#error "bond_kernel_avx2.cpp must be compiled with the flags of CMakeLists.txt's AVX2 units"
#endif

namespace breccia {

void bond_kernel_avx2(const BondKernelArgs& a, std::int64_t lo, std::int64_t hi) { bond_kernel_range(a, lo, hi); }

}  // namespace breccia
