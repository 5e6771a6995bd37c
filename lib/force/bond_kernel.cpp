// The scalar level of the bond kernel (--simd scalar, and CPUs without AVX2):
// the bond law itself, bond by bond (the wide levels copy each block of
// bonds' body values first, which one lane at a time only costs).
#include "force/bond_kernel.hpp"

#include <cstddef>

#include "force/bond_law.hpp"
#include "state/bodies.hpp"

namespace breccia {

BondKernelArgs bond_kernel_args(const Bodies& b, Bonds& bd, const BondStrength* strengths, std::uint8_t* fail,
                                double* fx, double* fy, double* px, double* py, double* m) {
  // (The kernels read the strengths as rows of 4 doubles.)
  static_assert(sizeof(BondStrength) == 4 * sizeof(double) && offsetof(BondStrength, sigma_c) == 8 &&
                offsetof(BondStrength, cohesion) == 16 && offsetof(BondStrength, mu_b) == 24);
  return {b.x.data(), b.y.data(), b.qc.data(), b.qs.data(), b.theta.data(),
          bd.i.data(), bd.j.data(), bd.strength.data(), bd.mode.data(),
          bd.aix.data(), bd.aiy.data(), bd.ajx.data(), bd.ajy.data(),
          bd.nix.data(), bd.niy.data(), bd.njx.data(), bd.njy.data(),
          bd.length.data(), bd.kn.data(), bd.ks.data(), bd.kr.data(), bd.theta0.data(),
          reinterpret_cast<const double*>(strengths),
          bd.fn.data(), bd.fs.data(), bd.moment.data(), fail,
          fx, fy, px, py, m};
}

void bond_kernel_scalar(const BondKernelArgs& a, std::int64_t lo, std::int64_t hi) {
  for (std::int64_t k = lo; k < hi; ++k) {
    a.fail[k] = 0;
    if (a.mode[k] != 0) continue;  // broken: its forces at failure kept
    const std::int32_t i = a.i[k], j = a.j[k];
    const Rot qi{a.qc[i], a.qs[i]}, qj{a.qc[j], a.qs[j]};
    const Vec2 mi = Vec2{a.x[i], a.y[i]} + rotate(qi, {a.aix[k], a.aiy[k]});
    const Vec2 mj = Vec2{a.x[j], a.y[j]} + rotate(qj, {a.ajx[k], a.ajy[k]});
    const BondForce f = bond_force(mi, mj, rotate(qi, {a.nix[k], a.niy[k]}), rotate(qj, {a.njx[k], a.njy[k]}),
                                   (a.theta[j] - a.theta[i]) - a.theta0[k], a.kn[k], a.ks[k], a.kr[k]);
    a.fn[k] = f.fn;
    a.fs[k] = f.fs;
    a.moment[k] = f.m;
    const double* s = a.strengths + 4 * static_cast<std::int64_t>(a.strength[k]);
    const BondStrength strength{s[0], s[1], s[2], s[3]};
    a.fail[k] = static_cast<std::uint8_t>(bond_failure(bond_stress(f.fn, f.fs, f.m, a.length[k]), strength));
    a.fx[k] = f.force_on_i.x;
    a.fy[k] = f.force_on_i.y;
    a.px[k] = f.point.x;
    a.py[k] = f.point.y;
    a.m[k] = f.moment_on_i;
  }
}

}  // namespace breccia
