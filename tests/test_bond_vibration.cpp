// Small-amplitude vibration of a bonded pair of squares (tests/bond_scene.hpp),
// damping off, against the exact eigenfrequencies of the 2-body, 6-DOF system.
//
// Derivation (side s, mass m = rho s^2, I = m s^2 / 6, centroids at (-+s/2, 0),
// anchor at the origin, normal +x). To first order the anchor gap is
//   dn = x1 - x0,   ds = y1 - y0 - (theta0 + theta1) s / 2,   dtheta = theta1 - theta0,
// and U = (kn dn^2 + ks ds^2 + kr dtheta^2) / 2, kr = kn s^2 / 12.
// - x: two equal masses on a spring kn: omega_n^2 = 2 kn / m.
// - (y, theta) splits under the half-turn symmetry about the anchor:
//   * y1 = y0, theta1 = -theta0: ds = 0 identically, so the rotation spring
//     alone acts: I theta0'' = -2 kr theta0, omega_r^2 = 2 kr / I = kn / m.
//     (Plus a rigid translation.)
//   * y1 = -y0 = y, theta0 = theta1 = psi: contains the rigid rotation of the
//     pair (y = s psi / 2); the other mode is mass-orthogonal to it:
//     2 m y (s/2) + 2 I psi = 0, psi = -3 y / s, so ds = 2 y + 3 y = 5 y,
//     T = (2 m + 2 I 9 / s^2) y'^2 / 2 = 5 m y'^2 / 2, U = 25 ks y^2 / 2:
//     omega_s^2 = 5 ks / m  (= ks (2/m + 2 (s/2)^2 / I)).
// Leapfrog (the integrator of docs/model.md section 4, undamped) integrates a
// linear mode of frequency omega exactly as x_n = A sin(n theta) with
// sin(theta / 2) = omega dt / 2: the measured frequency is compared with
// omega_h = (2 / dt) asin(omega dt / 2) (here within 2e-6 of omega anyway).
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "bond_scene.hpp"
#include "step/critical_dt.hpp"

using namespace breccia;
using test::BondedBar;

namespace {

// Runs `steps` steps and returns the angular frequency of signal(w) from its
// zero crossings (linear interpolation between samples): (K - 1) pi over the
// time from the first to the K-th crossing. Sample n is the bond output of
// step n, computed from the positions at t = n dt.
double measured_omega(BondedBar& b, int steps, const std::function<double(const World&)>& signal, int* crossings) {
  std::vector<double> tc;
  double prev = 0.0;
  const double dt = b.w.config.dt;
  for (int n = 0; n < steps; ++n) {
    step_world(b.w);
    const double v = signal(b.w);
    if (n > 0 && ((prev < 0.0 && v >= 0.0) || (prev > 0.0 && v <= 0.0)))
      tc.push_back(dt * ((n - 1) + prev / (prev - v)));
    prev = v;
  }
  *crossings = static_cast<int>(tc.size());
  if (tc.size() < 2) return 0.0;
  return (static_cast<double>(tc.size()) - 1.0) * M_PI / (tc.back() - tc.front());
}

double leapfrog_omega(double omega, double dt) { return 2.0 / dt * std::asin(0.5 * omega * dt); }

// Tolerance on the relative frequency against the leapfrog value omega_h:
// 1e-8. Error sources: crossing interpolation (the secant root of a sampled
// sine is off by ~ (omega dt)^3 / 12 of a step, ~1e-8 step per crossing,
// averaged over ~ 1e5 steps); nonlinearity of the bond geometry at amplitude
// A / s = 1e-5 (frequency shift O((A/s)^2) = 1e-10); round-off of the gap,
// ~1e-16 x 0.05 m against a 1e-6 m amplitude, 5e-12 per sample. (Observed:
// 2e-11.) Against the continuous omega the leapfrog dispersion (omega dt)^2 / 24
// <= 1.4e-6 adds in: 1e-5 there.
constexpr double kRelTol = 1e-8;
constexpr double kRelTolContinuous = 1e-5;
constexpr double kAmp = 1e-6;  // m, displacement amplitude

BondedBar bar() {
  BondedBar b = test::bonded_bar(test::scaled_strength(35e6));  // strong: nothing breaks
  b.w.config.dt = 2e-6;  // omega_s dt = 5.7e-3
  return b;
}

}  // namespace

TEST_CASE("normal mode: omega = sqrt(2 kn / m)") {
  BondedBar b = bar();
  const double omega = std::sqrt(2.0 * b.kn / b.mass);  // 1789 1/s
  const double v = 0.5 * kAmp * omega;                  // each half, so dn = A sin(omega t)
  b.w.bodies.vx[0] = -v;
  b.w.bodies.vx[1] = +v;
  const int steps = static_cast<int>(10.5 * 2.0 * M_PI / omega / b.w.config.dt);  // 10.5 periods
  int nc = 0;
  const double wm = measured_omega(b, steps, [](const World& w) { return w.bonds.fn[0]; }, &nc);
  CHECK(nc >= 20);
  CHECK(wm == doctest::Approx(leapfrog_omega(omega, b.w.config.dt)).epsilon(kRelTol));
  CHECK(wm == doctest::Approx(omega).epsilon(kRelTolContinuous));
  CHECK(b.w.breaks.empty());
  // Pure mode: nothing else moves.
  CHECK(std::fabs(b.w.bonds.fs[0]) <= 1e-9 * b.kn * kAmp);
  CHECK(std::fabs(b.w.bonds.moment[0]) <= 1e-9 * b.kn * kAmp * b.s);
}

TEST_CASE("shear mode: omega = sqrt(5 ks / m) (shear spring at the lever arm s/2)") {
  BondedBar b = bar();
  const double omega = std::sqrt(5.0 * b.ks / b.mass);  // 2828 1/s
  // Mode shape: y1 = -y0 = y, theta = -3 y / s for both; ds = 5 y.
  const double vy = kAmp * omega / 5.0;  // ds = A sin(omega t)
  b.w.bodies.vy[0] = -vy;
  b.w.bodies.vy[1] = +vy;
  b.w.bodies.w[0] = b.w.bodies.w[1] = -3.0 * vy / b.s;
  const int steps = static_cast<int>(10.5 * 2.0 * M_PI / omega / b.w.config.dt);
  int nc = 0;
  double peak = 0.0;
  const double wm = measured_omega(
      b, steps,
      [&peak](const World& w) {
        peak = std::fmax(peak, std::fabs(w.bonds.fs[0]));
        return w.bonds.fs[0];
      },
      &nc);
  CHECK(nc >= 20);
  CHECK(wm == doctest::Approx(leapfrog_omega(omega, b.w.config.dt)).epsilon(kRelTol));
  CHECK(wm == doctest::Approx(omega).epsilon(kRelTolContinuous));
  // The amplitude confirms the mode shape: peak |Fs| = ks A (sampling the
  // crest within omega dt / 2 of its phase: relative error < (omega dt)^2 / 8 = 4e-6).
  CHECK(peak == doctest::Approx(b.ks * kAmp).epsilon(1e-4));
  // The pair as a whole does not turn: zero angular momentum about the origin.
  const Bodies& q = b.w.bodies;
  double l = 0.0;
  for (int i = 0; i < 2; ++i) l += q.mass[i] * (q.x[i] * q.vy[i] - q.y[i] * q.vx[i]) + q.inertia[i] * q.w[i];
  CHECK(std::fabs(l) <= 1e-9 * b.mass * b.s * vy);
}

TEST_CASE("rotation mode: omega = sqrt(2 kr / I) = sqrt(kn / m) for squares") {
  BondedBar b = bar();
  const double omega = std::sqrt(2.0 * b.kr / b.inertia);  // 1265 1/s
  CHECK(omega == doctest::Approx(std::sqrt(b.kn / b.mass)).epsilon(1e-14));
  const double ang = kAmp / b.s;                // dtheta amplitude 1e-5 rad
  const double w0 = 0.5 * ang * omega;          // theta1 = -theta0
  b.w.bodies.w[0] = -w0;
  b.w.bodies.w[1] = +w0;
  const int steps = static_cast<int>(10.5 * 2.0 * M_PI / omega / b.w.config.dt);
  int nc = 0;
  double peak = 0.0, shear = 0.0;
  const double wm = measured_omega(
      b, steps,
      [&](const World& w) {
        peak = std::fmax(peak, std::fabs(w.bonds.moment[0]));
        shear = std::fmax(shear, std::fabs(w.bonds.fs[0]));
        return w.bonds.moment[0];
      },
      &nc);
  CHECK(nc >= 20);
  CHECK(wm == doctest::Approx(leapfrog_omega(omega, b.w.config.dt)).epsilon(kRelTol));
  CHECK(wm == doctest::Approx(omega).epsilon(kRelTolContinuous));
  CHECK(peak == doctest::Approx(b.kr * ang).epsilon(1e-4));
  // Decoupled from shear to first order (ds = 0 in this mode): the shear force
  // stays at round-off level, far below ks times the rotation's lever motion.
  CHECK(shear <= 1e-6 * b.ks * kAmp);
}

TEST_CASE("the three frequencies are below the critical-step estimate of check_time_step") {
  // check_time_step's rotational estimate for this pair with contacts included
  // must bound every bond mode, or the step it allows would be unstable.
  BondedBar b = bar();
  const TimeStepCheck c = check_time_step(b.w);
  const double wmax = 2.0 / c.dt_critical;
  CHECK(std::sqrt(2.0 * b.kn / b.mass) < wmax);
  CHECK(std::sqrt(5.0 * b.ks / b.mass) < wmax);
  CHECK(std::sqrt(2.0 * b.kr / b.inertia) < wmax);
}
