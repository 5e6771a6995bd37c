// The AVX-512 instantiation of the bond kernel (8 lanes, -mavx512f -mavx512dq -mavx512vl -mno-fma; CMakeLists.txt).
#include <cmath>
#include <cstdint>

#include "force/bond_kernel.hpp"

namespace {
#include "force/bond_kernel_impl.hpp"
}  // namespace

#if !defined(__AVX512F__) || (defined(__FMA__) && !defined(__clang__))
#error "bond_kernel_avx512.cpp must be compiled with the flags of CMakeLists.txt's AVX-512 units"
#endif

namespace breccia {

void bond_kernel_avx512(const BondKernelArgs& a, std::int64_t lo, std::int64_t hi) { bond_kernel_range(a, lo, hi); }

}  // namespace breccia
