// Fabric and force anisotropies (paper eqs. 3-5, 7) recovered from contact sets
// built to follow the Fourier forms exactly.
//
// Sampling: theta_i = G^-1((i + 1/2) / N) with G the CDF of
// E(theta) = [1 + a cos 2(theta - theta_a)] / pi on [0, pi). A sum over these
// contacts of g(theta_i) is the midpoint rule in u = G(theta) of a smooth
// function periodic in u (theta(u + 1) = theta(u) + pi and g has period pi), so
// it converges faster than any power of 1/N: the tensor measures are exact to
// round-off (N = 1e5 sums of O(1) terms: ~1e-12), checked at 1e-9.
//
// Binned measure (M bins, half-width h = pi / 2M): the bin counts are exact up
// to one contact per bin, so |da| <= 2M / (N sinc) (3.6e-5 for M = 18, N = 1e6).
// A bin mean of fn is int fn E / int E over the bin = fn(centre)
// + (h^2/3)(fn''/2 + fn' E'/E) + O(h^4). The fn''/2 term is the sinc attenuation
// the measure divides out; the fn' E'/E term is left. For coaxial directions and
// small a it biases f0 by +(2h^2/3) a a_n f0 and a_n by -(h^2/3)(a^2 + 2 a a_n) a_n,
// a_t by +(h^2/3)(a^2 - 2 a a_n) a_t. With a = 0.4, a_n = 0.3, a_t = 0.15, M = 18
// (h^2/3 = 2.54e-3): |da_n| ~ 3e-4, |df0/f0| ~ 6e-4, |da_t| ~ 3e-5. Tolerances
// 1e-3 (a_n, a_t, relative f0) leave a factor ~3 for the O(h^4) and O(a^3)
// terms; the test also checks the a_n bias falls ~4x when M doubles.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "geom/rng.hpp"
#include "measure/fabric.hpp"
#include "measure/stress.hpp"

using namespace breccia;

namespace {
constexpr double kPi = std::numbers::pi;

struct Model {
  double a, ta, an, tn, at, tt, f0;
};

std::vector<ContactSample> sample(const Model& m, int n) {
  std::vector<ContactSample> c;
  c.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double u = (i + 0.5) / n;
    double th = kPi * u;
    for (int it = 0; it < 50; ++it) {
      const double g = (th + 0.5 * m.a * (std::sin(2 * (th - m.ta)) + std::sin(2 * m.ta))) / kPi - u;
      const double step = g / ((1 + m.a * std::cos(2 * (th - m.ta))) / kPi);
      th -= step;
      if (std::fabs(step) < 1e-15) break;
    }
    Vec2 nrm{std::cos(th), std::sin(th)};
    if (i % 2) nrm = -nrm;  // n and -n are one orientation: exercise the folding
    const double fn = m.f0 * (1 + m.an * std::cos(2 * (th - m.tn)));
    const double ft = -m.f0 * m.at * std::sin(2 * (th - m.tt));
    c.push_back({nrm, fn, ft});
  }
  return c;
}

/// Angle difference modulo pi (directions of a cos 2theta form).
double dangle(double x, double y) {
  double d = std::fmod(x - y, kPi);
  if (d > kPi / 2) d -= kPi;
  if (d < -kPi / 2) d += kPi;
  return std::fabs(d);
}
}  // namespace

TEST_CASE("tensor measure recovers coaxial and non-coaxial Fourier forms to round-off") {
  for (const Model m : {Model{0.4, 1.2, 0.3, 1.2, 0.15, 1.2, 250.0},
                        Model{0.25, -0.4, 0.5, 0.9, 0.2, 1.5, 1.0}}) {
    const auto c = sample(m, 100000);
    const Anisotropy r = anisotropy_tensor(c);
    CHECK(r.n == 100000);
    CHECK(r.a == doctest::Approx(m.a).epsilon(1e-9));
    CHECK(dangle(r.theta_a, m.ta) < 1e-9);
    CHECK(r.a_n == doctest::Approx(m.an).epsilon(1e-9));
    CHECK(dangle(r.theta_n, m.tn) < 1e-9);
    CHECK(r.a_t == doctest::Approx(m.at).epsilon(1e-9));
    CHECK(dangle(r.theta_t, m.tt) < 1e-9);
    CHECK(r.f0 == doctest::Approx(m.f0).epsilon(1e-9));
  }
}

TEST_CASE("binned measure recovers the Fourier forms within the derived bin bias") {
  const Model m{0.4, 1.2, 0.3, 1.2, 0.15, 1.2, 250.0};
  const auto c = sample(m, 1000000);
  const Anisotropy r = anisotropy_binned(c, 18);
  CHECK(r.n == 1000000);
  CHECK(std::fabs(r.a - m.a) < 1e-4);
  CHECK(dangle(r.theta_a, m.ta) < 1e-4);
  CHECK(std::fabs(r.a_n - m.an) < 1e-3);
  CHECK(std::fabs(r.a_t - m.at) < 1e-3);
  CHECK(dangle(r.theta_n, m.tn) < 1e-3);
  CHECK(dangle(r.theta_t, m.tt) < 1e-3);
  CHECK(std::fabs(r.f0 / m.f0 - 1) < 1e-3);
  // The leftover bias is O(h^2): doubling the bins cuts it about fourfold.
  const double e18 = std::fabs(r.a_n - m.an);
  const double e36 = std::fabs(anisotropy_binned(c, 36).a_n - m.an);
  MESSAGE("a_n bias M=18: " << e18 << "  M=36: " << e36);
  CHECK(e36 < 0.4 * e18);

  // Non-coaxial force directions: same order of bias (measured: 2.4e-4 a_n,
  // 1.2e-4 a_t, 8e-5 rad).
  const Model q{0.25, -0.4, 0.5, 0.9, 0.2, 1.5, 1.0};
  const Anisotropy s = anisotropy_binned(sample(q, 1000000), 18);
  CHECK(std::fabs(s.a - q.a) < 1e-4);
  CHECK(std::fabs(s.a_n - q.an) < 1e-3);
  CHECK(std::fabs(s.a_t - q.at) < 1e-3);
  CHECK(dangle(s.theta_n, q.tn) < 1e-3);
  CHECK(dangle(s.theta_t, q.tt) < 1e-3);
}

TEST_CASE("binned measure is exact up to point spacing when the fabric is isotropic") {
  // a = 0 and m = N/M regularly spaced contacts per bin: the bin mean of
  // cos 2(theta - theta_n) is the Dirichlet factor sin(pi/M) / (m sin(pi/(mM)))
  // times the centre value, which differs from sinc(pi/M) by (pi/M)^2 / (6 m^2)
  // relative = 5e-9 for M = 18, m = 1000: tolerance 1e-7.
  const int M = 18, N = 18000;
  const double an = 0.35, tn = 0.7, at = 0.12, tt = 0.7, f0 = 3.0;
  std::vector<ContactSample> c;
  for (int i = 0; i < N; ++i) {
    const double th = (i + 0.5) * kPi / N;
    c.push_back({{std::cos(th), std::sin(th)}, f0 * (1 + an * std::cos(2 * (th - tn))),
                 -f0 * at * std::sin(2 * (th - tt))});
  }
  const Anisotropy r = anisotropy_binned(c, M);
  CHECK(r.a < 1e-12);
  CHECK(std::fabs(r.a_n - an) < 1e-7);
  CHECK(std::fabs(r.a_t - at) < 1e-7);
  CHECK(std::fabs(r.f0 - f0) < 1e-7 * f0);
  CHECK(dangle(r.theta_n, tn) < 1e-7);
  CHECK(dangle(r.theta_t, tt) < 1e-7);
}

TEST_CASE("isotropic contact sets give a ~ 0") {
  // Regular angles: sum of cos 2theta over a full period vanishes to round-off.
  // Offset by half a step so that no angle sits on a bin edge (where rounding
  // would pick the bin) and every 10-degree bin holds exactly 100.
  std::vector<ContactSample> reg;
  for (int i = 0; i < 3600; ++i) {
    const double th = 2 * kPi * (i + 0.5) / 3600;
    reg.push_back({{std::cos(th), std::sin(th)}, 1.0, 0.0});
  }
  CHECK(anisotropy_tensor(reg).a < 1e-12);
  CHECK(anisotropy_binned(reg, 18).a < 1e-12);
  CHECK(anisotropy_tensor(reg).a_n < 1e-12);
  // Pseudo-random uniform angles: a = 2 |mean exp(2i theta)| is Rayleigh with
  // E[a^2] = 4/N; P(a > 6/sqrt(N)) = exp(-9) ~ 1e-4 (and the seed is fixed).
  Rng rng{12345, 0};
  std::vector<ContactSample> rnd;
  const int N = 20000;
  for (int i = 0; i < N; ++i) {
    const double th = rng.uniform(0.0, 2 * kPi);
    rnd.push_back({{std::cos(th), std::sin(th)}, 1.0, 0.0});
  }
  CHECK(anisotropy_tensor(rnd).a < 6 / std::sqrt(N));
  CHECK(anisotropy_binned(rnd, 18).a < 6 / std::sqrt(N) + 2.0 * 18 / N);
  // Constant fn on any set: no normal-force anisotropy (binned: every bin mean equal).
  CHECK(anisotropy_binned(rnd, 18).a_n < 1e-12);
  CHECK(anisotropy_binned(rnd, 18).f0 == doctest::Approx(1.0).epsilon(1e-12));
}

TEST_CASE("eq. 7 numbers and the stress it predicts") {
  CHECK(stress_force_fabric_estimate(0.2, 0.3, 0.1) == doctest::Approx(0.6 / 2.06).epsilon(1e-14));
  CHECK(stress_force_fabric_estimate(0.0, 0.0, 0.0) == 0.0);
  CHECK(coaxial(0.3, 1.0, 1.0 + kPi / 2) == doctest::Approx(-0.3).epsilon(1e-14));

  // Stress from the sampled contacts with branch l0 n (eq. 6 with constant l0):
  // for coaxial anisotropies (s1 - s3)/(s1 + s3) equals eq. 7 exactly in the
  // continuum, so to round-off here (spectral quadrature, see top).
  const Model m{0.4, 1.2, 0.3, 1.2, 0.15, 1.2, 250.0};
  const auto c = sample(m, 100000);
  std::vector<ForceBranch> fb;
  const double l0 = 0.01;
  for (const ContactSample& s : c) fb.push_back({s.fn * s.normal + s.ft * perp(s.normal), l0 * s.normal});
  const Principal p = principal(average_stress(fb, 1.0));
  const double expect = stress_force_fabric_estimate(m.a, m.an, m.at);
  CHECK(sin_phi_mobilised(p.s1, p.s3) == doctest::Approx(expect).epsilon(1e-9));
  CHECK(dangle(p.angle_rad, m.ta) < 1e-9);
  const Anisotropy r = anisotropy_tensor(c);
  CHECK(stress_force_fabric_estimate(r, p.angle_rad) == doctest::Approx(expect).epsilon(1e-9));
  // contact_sample() inverts f = fn n + ft t.
  const ContactSample back = contact_sample(c[7].normal, fb[7].force);
  CHECK(back.fn == doctest::Approx(c[7].fn).epsilon(1e-14));
  CHECK(back.ft == doctest::Approx(c[7].ft).epsilon(1e-12).scale(m.f0));
}

TEST_CASE("rose diagram: symmetric, fractions sum to 1, bin means") {
  // Two contacts: normal at 10 deg (fn 2, ft 1) and at 100 deg given as -n
  // (i.e. 280 deg; fn 4, ft -1). 12 sectors of 30 deg.
  const double d = kPi / 180;
  const std::vector<ContactSample> c{{{std::cos(10 * d), std::sin(10 * d)}, 2.0, 1.0},
                                     {{-std::cos(100 * d), -std::sin(100 * d)}, 4.0, -1.0}};
  const auto r = rose(c, 12);
  REQUIRE(r.size() == 12);
  double sum = 0;
  for (const RoseBin& b : r) sum += b.fraction;
  CHECK(sum == doctest::Approx(1.0).epsilon(1e-15));
  // 10 -> sector 0, 190 -> 6; 100 -> 3, 280 -> 9.
  for (int k : {0, 6}) {
    CHECK(r[k].count == 1);
    CHECK(r[k].fraction == 0.25);
    CHECK(r[k].mean_fn == 2.0);
    CHECK(r[k].mean_ft == 1.0);
  }
  for (int k : {3, 9}) {
    CHECK(r[k].count == 1);
    CHECK(r[k].mean_fn == 4.0);
    CHECK(r[k].mean_ft == -1.0);
  }
  CHECK(r[1].count == 0);
  CHECK(r[1].mean_fn == 0.0);
  CHECK(r[0].theta_lo == 0.0);
  CHECK(r[11].theta_hi == doctest::Approx(2 * kPi).epsilon(1e-15));
}

TEST_CASE("edge cases") {
  const std::vector<ContactSample> none;
  CHECK(anisotropy_binned(none, 18).n == 0);
  CHECK(anisotropy_tensor(none).a == 0.0);
  CHECK_THROWS_AS(anisotropy_binned(none, 2), std::invalid_argument);
  CHECK_THROWS_AS(rose(none, 0), std::invalid_argument);
  // All contacts in one bin: force fit impossible -> zeros, f0 = the bin mean.
  // The fabric reads 2 / sinc(pi/18): the correction assumes contacts spread
  // over the bin (the tensor, which sees the exact angle, gives 2).
  const std::vector<ContactSample> one{{{1, 0}, 2.0, 0.0}, {{1, 0}, 4.0, 0.0}};
  const Anisotropy r = anisotropy_binned(one, 18);
  const double x = kPi / 18;
  CHECK(r.a == doctest::Approx(2.0 * x / std::sin(x)).epsilon(1e-12));
  CHECK(anisotropy_tensor(one).a == doctest::Approx(2.0).epsilon(1e-12));
  CHECK(r.a_n == 0.0);
  CHECK(r.f0 == 3.0);
}
