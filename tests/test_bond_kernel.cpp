// The bond kernel (force/bond_kernel.hpp) against the bond law it vectorises
// (force/bond_law.hpp), bit for bit, at every SIMD level this CPU has: forces,
// moments, loads on body i and the failure mode of 1000 random bonds, with
// loads spread so that every mode occurs (tension, compression, shear, none),
// bonds already broken (their last forces kept, no failure reported), a pair
// of opposite edge normals (their mean of length 0: the law's fallback to
// i's normal), and ranges that start and end inside a block.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "force/bond_kernel.hpp"
#include "force/bond_law.hpp"
#include "geom/rng.hpp"
#include "simd_levels.hpp"

using namespace breccia;

namespace {

struct Scene {
  int nbodies = 300, nbonds = 1000;
  std::vector<double> x, y, qc, qs, th;
  std::vector<std::int32_t> i, j, strength;
  std::vector<std::uint8_t> mode;
  std::vector<double> aix, aiy, ajx, ajy, nix, niy, njx, njy, length, kn, ks, kr, theta0;
  std::vector<BondStrength> strengths{{35e6, 350e6, 75e6, 1.6}, {1e6, 1e7, 2e6, 0.5}, {1e9, 1e9, 0.0, 0.0}};

  Scene() {
    Rng r{2026, 0};
    for (int b = 0; b < nbodies; ++b) {
      const double a = r.uniform(-3.0, 3.0);
      x.push_back(r.uniform(0.0, 0.1));
      y.push_back(r.uniform(0.0, 0.1));
      th.push_back(a);
      qc.push_back(std::cos(a));
      qs.push_back(std::sin(a));
    }
    for (int k = 0; k < nbonds; ++k) {
      const auto bi = static_cast<std::int32_t>(r.below(nbodies - 1));
      i.push_back(bi);
      j.push_back(bi + 1 + static_cast<std::int32_t>(r.below(nbodies - 1 - bi)));
      strength.push_back(static_cast<std::int32_t>(r.below(3)));
      mode.push_back(k % 7 == 3 ? static_cast<std::uint8_t>(1 + r.below(3)) : 0);
      // Anchors of nearly the same world point: gaps of -1e-5..1e-5 m.
      const double wx = r.uniform(0.0, 0.1), wy = r.uniform(0.0, 0.1), gx = r.uniform(-1e-5, 1e-5),
                   gy = r.uniform(-1e-5, 1e-5);
      const auto local = [&](int b, double px, double py, double& lx, double& ly) {
        const double dx = px - x[b], dy = py - y[b];
        lx = qc[b] * dx + qs[b] * dy;
        ly = -qs[b] * dx + qc[b] * dy;
      };
      double lx, ly;
      local(bi, wx, wy, lx, ly);
      aix.push_back(lx), aiy.push_back(ly);
      local(j.back(), wx + gx, wy + gy, lx, ly);
      ajx.push_back(lx), ajy.push_back(ly);
      const double na = r.uniform(-3.0, 3.0), nb = na + r.uniform(-0.01, 0.01);
      nix.push_back(std::cos(na - th[bi])), niy.push_back(std::sin(na - th[bi]));
      njx.push_back(std::cos(nb - th[j.back()])), njy.push_back(std::sin(nb - th[j.back()]));
      length.push_back(r.uniform(1e-3, 5e-3));
      kn.push_back(r.uniform(1e9, 1e11));
      ks.push_back(r.uniform(1e8, 1e10));
      kr.push_back(kn.back() * length.back() * length.back() / 12.0);
      theta0.push_back(th[j.back()] - th[bi] + r.uniform(-1e-3, 1e-3));
    }
  }
};

struct Out {
  std::vector<double> fn, fs, moment, fx, fy, px, py, m;
  std::vector<std::uint8_t> fail;
  explicit Out(std::size_t n) : fn(n, -7.0), fs(n, -7.0), moment(n, -7.0), fx(n), fy(n), px(n), py(n), m(n), fail(n, 9) {}
};

Out run(const Scene& s, SimdLevel level, std::int64_t lo, std::int64_t hi) {
  Out o(s.i.size());
  const BondKernelArgs a{s.x.data(), s.y.data(), s.qc.data(), s.qs.data(), s.th.data(),
                         s.i.data(), s.j.data(), s.strength.data(), s.mode.data(),
                         s.aix.data(), s.aiy.data(), s.ajx.data(), s.ajy.data(),
                         s.nix.data(), s.niy.data(), s.njx.data(), s.njy.data(),
                         s.length.data(), s.kn.data(), s.ks.data(), s.kr.data(), s.theta0.data(),
                         reinterpret_cast<const double*>(s.strengths.data()),
                         o.fn.data(), o.fs.data(), o.moment.data(), o.fail.data(),
                         o.fx.data(), o.fy.data(), o.px.data(), o.py.data(), o.m.data()};
  switch (level) {
    case SimdLevel::avx512: bond_kernel_avx512(a, lo, hi); break;
    case SimdLevel::avx2: bond_kernel_avx2(a, lo, hi); break;
    default: bond_kernel_scalar(a, lo, hi); break;
  }
  return o;
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("every SIMD level gives the bond law's bits, and every failure mode occurs") {
  const Scene s;
  std::array<int, 4> modes{};
  for (const SimdLevel level : test::simd_levels()) {
    CAPTURE(std::string(simd_name(level)));
    const std::int64_t lo = 5, hi = 1000 - 9;  // inside the first and the last block
    const Out o = run(s, level, lo, hi);
    int bad = 0;
    for (std::int64_t k = 0; k < 1000; ++k) {
      if (k < lo || k >= hi) {  // outside the range: untouched
        bad += !(o.fn[k] == -7.0 && o.fail[k] == 9);
        continue;
      }
      const int bi = s.i[k], bj = s.j[k];
      const Rot qi{s.qc[bi], s.qs[bi]}, qj{s.qc[bj], s.qs[bj]};
      const Vec2 mi = Vec2{s.x[bi], s.y[bi]} + rotate(qi, {s.aix[k], s.aiy[k]});
      const Vec2 mj = Vec2{s.x[bj], s.y[bj]} + rotate(qj, {s.ajx[k], s.ajy[k]});
      const BondForce f = bond_force(mi, mj, rotate(qi, {s.nix[k], s.niy[k]}), rotate(qj, {s.njx[k], s.njy[k]}),
                                     (s.th[bj] - s.th[bi]) - s.theta0[k], s.kn[k], s.ks[k], s.kr[k]);
      if (s.mode[k] != 0) {  // broken: nothing reported, the last forces kept
        bad += !(o.fail[k] == 0 && o.fn[k] == -7.0 && o.fs[k] == -7.0 && o.moment[k] == -7.0);
        continue;
      }
      const auto mode = bond_failure(bond_stress(f.fn, f.fs, f.m, s.length[k]), s.strengths[s.strength[k]]);
      if (level == SimdLevel::scalar) ++modes[static_cast<int>(mode)];
      const bool ok = o.fail[k] == static_cast<std::uint8_t>(mode) && same(o.fn[k], f.fn) && same(o.fs[k], f.fs) &&
                      same(o.moment[k], f.m) && same(o.fx[k], f.force_on_i.x) && same(o.fy[k], f.force_on_i.y) &&
                      same(o.px[k], f.point.x) && same(o.py[k], f.point.y) && same(o.m[k], f.moment_on_i);
      if (!ok) MESSAGE("bond " << k << " differs");
      bad += !ok;
    }
    CHECK(bad == 0);
  }
  for (int m = 0; m < 4; ++m) {
    CAPTURE(m);
    CHECK(modes[m] >= 20);  // each mode (none, tension, compression, shear) exercised
  }
}

TEST_CASE("opposite edge normals: their mean has length 0 and i's normal is used") {
  Scene s;
  const std::int64_t k = 11;
  const int bi = s.i[k], bj = s.j[k];
  REQUIRE(s.mode[k] == 0);
  // j turned as i, its normal the exact opposite: the world normals cancel exactly.
  s.th[bj] = s.th[bi], s.qc[bj] = s.qc[bi], s.qs[bj] = s.qs[bi];
  s.njx[k] = -s.nix[k], s.njy[k] = -s.niy[k];
  const Rot q{s.qc[bi], s.qs[bi]};
  const Vec2 ni = rotate(q, {s.nix[k], s.niy[k]}), nj = rotate(q, {s.njx[k], s.njy[k]});
  REQUIRE(ni.x + nj.x == 0.0);
  REQUIRE(ni.y + nj.y == 0.0);
  const Vec2 mi = Vec2{s.x[bi], s.y[bi]} + rotate(q, {s.aix[k], s.aiy[k]});
  const Vec2 mj = Vec2{s.x[bj], s.y[bj]} + rotate(q, {s.ajx[k], s.ajy[k]});
  const BondForce f = bond_force(mi, mj, ni, nj, -s.theta0[k], s.kn[k], s.ks[k], s.kr[k]);
  CHECK(same(f.fn, s.kn[k] * dot(mj - mi, ni)));  // the fallback: n = i's normal
  for (const SimdLevel level : test::simd_levels()) {
    CAPTURE(std::string(simd_name(level)));
    const Out o = run(s, level, k, k + 1);
    CHECK(same(o.fn[k], f.fn));
    CHECK(same(o.fs[k], f.fs));
    CHECK(same(o.fx[k], f.force_on_i.x));
  }
}
