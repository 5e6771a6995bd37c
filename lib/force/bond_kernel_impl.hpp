// The body of the bond kernels (bond_kernel.hpp), included by each of its
// two wide units inside an anonymous namespace (each unit includes <cmath>,
// <cstdint> and force/bond_kernel.hpp first). Blocks of kBlock bonds in three
// loops: the bodies' and strengths' values of each bond copied into
// contiguous arrays (indexed loads: GCC 12 does not vectorise them for these
// CPUs, and its gathers measured slower than the copies on AMD Zen), the
// arithmetic without a branch so that it vectorises (the units are compiled
// with -fno-trapping-math: a division whose result is not selected may be
// evaluated), then the failure modes narrowed to bytes.

// No output array overlaps an input (the step's and the tests' arrays are
// distinct vectors): the loop needs no run-time alias checks.
#if defined(__clang__)
#define BRECCIA_BOND_IVDEP _Pragma("clang loop vectorize(assume_safety)")
#else
#define BRECCIA_BOND_IVDEP _Pragma("GCC ivdep")
#endif

constexpr std::int64_t kBlock = 64;

static void bond_kernel_range(const breccia::BondKernelArgs& a, std::int64_t lo, std::int64_t hi) {
  alignas(64) double xi[kBlock], yi[kBlock], ci[kBlock], si[kBlock], ti[kBlock];
  alignas(64) double xj[kBlock], yj[kBlock], cj[kBlock], sj[kBlock], tj[kBlock];
  alignas(64) double st[kBlock], sc[kBlock], coh[kBlock], mu[kBlock], intact[kBlock], md[kBlock];
  for (std::int64_t k0 = lo; k0 < hi; k0 += kBlock) {
    const std::int64_t n = hi - k0 < kBlock ? hi - k0 : kBlock;
    for (std::int64_t q = 0; q < n; ++q) {
      const std::int64_t i = a.i[k0 + q], j = a.j[k0 + q];
      xi[q] = a.x[i], yi[q] = a.y[i], ci[q] = a.qc[i], si[q] = a.qs[i], ti[q] = a.theta[i];
      xj[q] = a.x[j], yj[q] = a.y[j], cj[q] = a.qc[j], sj[q] = a.qs[j], tj[q] = a.theta[j];
      const double* s = a.strengths + 4 * static_cast<std::int64_t>(a.strength[k0 + q]);
      st[q] = s[0], sc[q] = s[1], coh[q] = s[2], mu[q] = s[3];
      intact[q] = a.mode[k0 + q] == 0 ? 1.0 : 0.0;
    }
    const double *aix = a.aix + k0, *aiy = a.aiy + k0, *ajx = a.ajx + k0, *ajy = a.ajy + k0;
    const double *bnix = a.nix + k0, *bniy = a.niy + k0, *bnjx = a.njx + k0, *bnjy = a.njy + k0;
    const double *len = a.length + k0, *kn = a.kn + k0, *ks = a.ks + k0, *kr = a.kr + k0, *th0 = a.theta0 + k0;
    double *fn = a.fn + k0, *fs = a.fs + k0, *mm = a.moment + k0;
    double *fx = a.fx + k0, *fy = a.fy + k0, *px = a.px + k0, *py = a.py + k0, *mo = a.m + k0;
    BRECCIA_BOND_IVDEP
    for (std::int64_t q = 0; q < n; ++q) {
      // anchors and normals in the world (rotated, then the centroid added)
      const double mix = xi[q] + (ci[q] * aix[q] - si[q] * aiy[q]);
      const double miy = yi[q] + (si[q] * aix[q] + ci[q] * aiy[q]);
      const double mjx = xj[q] + (cj[q] * ajx[q] - sj[q] * ajy[q]);
      const double mjy = yj[q] + (sj[q] * ajx[q] + cj[q] * ajy[q]);
      const double nix = ci[q] * bnix[q] - si[q] * bniy[q], niy = si[q] * bnix[q] + ci[q] * bniy[q];
      const double njx = cj[q] * bnjx[q] - sj[q] * bnjy[q], njy = sj[q] * bnjx[q] + cj[q] * bnjy[q];
      // bond_force
      double nx = nix + njx, ny = niy + njy;
      const double nl = std::sqrt(nx * nx + ny * ny);
      const double inv = 1.0 / nl;
      nx = nl > 0.0 ? inv * nx : nix;
      ny = nl > 0.0 ? inv * ny : niy;
      const double tx = -ny, ty = nx;
      const double dx = mjx - mix, dy = mjy - miy;
      const double f_n = kn[q] * (dx * nx + dy * ny);
      const double f_s = ks[q] * (dx * tx + dy * ty);
      const double m = kr[q] * ((tj[q] - ti[q]) - th0[q]);
      // bond_stress
      const double lb = len[q];
      const double bend = 6.0 * (m < 0.0 ? -m : m) / (lb * lb);
      const double sigma_n = -f_n / lb;
      const double s_t = f_n / lb + bend, s_c = -f_n / lb + bend;
      const double tau = (f_s < 0.0 ? -f_s : f_s) / lb;
      // bond_failure: the first criterion met, in the order tension, compression, shear
      const double shear = tau > 0.0 && tau >= coh[q] + mu[q] * sigma_n ? 3.0 : 0.0;
      const double mode = s_t >= st[q] ? 1.0 : s_c >= sc[q] ? 2.0 : shear;
      // A broken bond: no failure, and its forces at failure kept.
      const bool ok = intact[q] != 0.0;
      md[q] = ok ? mode : 0.0;
      fn[q] = ok ? f_n : fn[q];
      fs[q] = ok ? f_s : fs[q];
      mm[q] = ok ? m : mm[q];
      fx[q] = f_n * nx + f_s * tx;
      fy[q] = f_n * ny + f_s * ty;
      px[q] = 0.5 * (mix + mjx);
      py[q] = 0.5 * (miy + mjy);
      mo[q] = m;
    }
    for (std::int64_t q = 0; q < n; ++q) a.fail[k0 + q] = static_cast<std::uint8_t>(md[q]);
  }
}

#undef BRECCIA_BOND_IVDEP
