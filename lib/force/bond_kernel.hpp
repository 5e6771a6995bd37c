// The bond stage's loop (forces, failure test) as a kernel over plain arrays,
// at three levels like the narrow phase: scalar (the bond law of bond_law.hpp
// called bond by bond), AVX2 and AVX-512 (bond_kernel_impl.hpp, the lanes are
// bonds). Each lane does the operations of bond_force, bond_stress and
// bond_failure in their order, and division and square root are correctly
// rounded at every width, so every level gives the law's bits
// (tests/test_bond_kernel.cpp). The speed is the divider's: a
// bond needs a square root and four divisions, which one at a time kept the
// loop waiting on the divider; four or eight at a time they overlap.
//
// Plain pointers only, and no shared inline function in the wide kernels: a
// function compiled for AVX-512 must never be picked by the linker for the
// baseline units. Measured on the series-B assembly's bonds (bench_bonds,
// AMD EPYC): 88.6e6 bonds/s for the law, 1.09e8 AVX2, 1.14e8 AVX-512.
#pragma once
#include <cstdint>

namespace breccia {

struct Bodies;
struct Bonds;
struct BondStrength;

struct BondKernelArgs {
  // bodies (Bodies' arrays)
  const double *x, *y, *qc, *qs, *theta;
  // bonds (Bonds' arrays)
  const std::int32_t *i, *j, *strength;
  const std::uint8_t* mode;  ///< BreakMode before this step; 0 = intact
  const double *aix, *aiy, *ajx, *ajy, *nix, *niy, *njx, *njy, *length, *kn, *ks, *kr, *theta0;
  /// World::bond_strengths as rows of 4 doubles: sigma_t, sigma_c, cohesion, mu_b (Pa, Pa, Pa, -).
  const double* strengths;
  // Outputs. fn, fs, moment (N, N, N m) are written for intact bonds only
  // (a broken bond keeps its values at failure); fail is the BreakMode this
  // step (0 for a broken or holding bond); fx..m, the loads on body i (N, m,
  // N m), are written for every intact bond (by the wide levels for every
  // bond) and are meaningful for holding ones only.
  double *fn, *fs, *moment;
  std::uint8_t* fail;
  double *fx, *fy, *px, *py, *m;
};

/// The arguments for the bonds of `bd` between the bodies of `b`, with the
/// strengths `strengths` (World::bond_strengths) and the loads on body i
/// written to fx..m (one entry per bond each). Defined in bond_kernel.cpp, so
/// that the wide units see no inline function of Bodies or Bonds.
BondKernelArgs bond_kernel_args(const Bodies& b, Bonds& bd, const BondStrength* strengths, std::uint8_t* fail,
                                double* fx, double* fy, double* px, double* py, double* m);

/// Bonds [lo, hi).
void bond_kernel_scalar(const BondKernelArgs& a, std::int64_t lo, std::int64_t hi);
void bond_kernel_avx2(const BondKernelArgs& a, std::int64_t lo, std::int64_t hi);
void bond_kernel_avx512(const BondKernelArgs& a, std::int64_t lo, std::int64_t hi);

}  // namespace breccia
