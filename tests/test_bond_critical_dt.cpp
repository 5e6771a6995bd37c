// The critical time step with bonds (lib/step/critical_dt.hpp), for the
// two-square bonded pair of tests/bond_scene.hpp, against the documented
// formula evaluated by hand, and against the exact eigenfrequencies of the pair
// (derived in tests/test_bond_vibration.cpp: omega_n^2 = 2 kn / m, omega_s^2 =
// 5 ks / m, omega_r^2 = 2 kr / I).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bond_scene.hpp"
#include "step/critical_dt.hpp"

using namespace breccia;
using test::BondedBar;

namespace {

// The formula of critical_dt.hpp for a body of the pair, by hand: held by two
// contacts of stiffness k = max(kn, ks) of its material at its bounding radius
// r, and by the bond (kb = max(bond kn, bond ks) at the anchor arm |a| = s/2,
// rotational spring kr), against an equal neighbour:
//   omega_t^2 = 2 (2 k + kb) / m
//   omega_r^2 = 2 (2 k r^2 + kr + kb |a|^2) / I
// dt_crit = 2 / sqrt(omega_t^2 + omega_r^2) (the terms are summed: the shear
// spring at a lever arm couples translation and rotation; last test case).
struct HandDt {
  double omega_t, omega_r, dt;
};
HandDt hand_dt(double k, double kb, double kr, double s, double m, double inertia) {
  const double r = s / std::sqrt(2.0);  // half diagonal of the square
  const double a = 0.5 * s;
  HandDt h;
  h.omega_t = std::sqrt(2.0 * (2.0 * k + kb) / m);
  h.omega_r = std::sqrt(2.0 * (2.0 * k * r * r + kr + kb * a * a) / inertia);
  h.dt = 2.0 / std::sqrt(h.omega_t * h.omega_t + h.omega_r * h.omega_r);
  return h;
}

}  // namespace

TEST_CASE("bonds lower dt_critical; its value is the documented formula; dt above it is unsafe") {
  const Material mat{};  // kn = ks = 2e7 N/m, density 2500
  // Bond kn = 4e7 N/m, ks = 3e7 N/m: the estimate uses max(kn, ks) = 4e7.
  BondedBar b = test::bonded_bar(test::scaled_strength(35e6), 0.1, 4.0e7, 3.0e7, mat);
  const double s = b.s, m = b.mass, inertia = b.inertia;
  const double k = std::max(mat.kn, mat.ks), kb = 4.0e7, kr = 4.0e7 * s * s / 12.0;
  CHECK(b.w.bonds.kr[0] == doctest::Approx(kr).epsilon(1e-15));
  // Hand values: omega_t^2 = 2 (4e7 + 4e7) / 25 = 6.4e6; omega_r^2 =
  // 2 (2e5 + 3.333e4 + 1e5) / (25 x 0.01 / 6) = 1.6e7 (the larger term),
  // omega = sqrt(2.24e7) = 4733 1/s, dt_crit = 4.226e-4 s.
  const HandDt h = hand_dt(k, kb, kr, s, m, inertia);
  CHECK(h.omega_r == doctest::Approx(4000.0).epsilon(1e-12));
  CHECK(h.dt == doctest::Approx(2.0 / std::sqrt(2.24e7)).epsilon(1e-12));
  b.w.config.dt = 1e-4;
  const TimeStepCheck c = check_time_step(b.w);
  // Same formula, different order of operations: 1e-12 relative.
  CHECK(c.dt_critical == doctest::Approx(h.dt).epsilon(1e-12));
  CHECK(c.rotational);
  CHECK(c.body == 0);  // both bodies are alike; the first one is reported
  CHECK(c.ratio == doctest::Approx(1e-4 / h.dt).epsilon(1e-12));
  CHECK_FALSE(c.unsafe);
  CHECK_FALSE(c.warn);
  CHECK(c.message.empty());

  // Without the bond (both squares alone, contacts only): omega_t^2 = 3.2e6,
  // omega_r^2 = 2 (2 k r^2) / I = 9.6e6: the bond lowers dt_crit.
  World alone;
  const auto ma = add_material(alone, mat);
  add_polygon_body(alone, test::box(-s, -0.5 * s, 0.0, 0.5 * s), ma);
  add_polygon_body(alone, test::box(0.0, -0.5 * s, s, 0.5 * s), ma);
  const HandDt h0 = hand_dt(k, 0.0, 0.0, s, m, inertia);
  const TimeStepCheck c0 = check_time_step(alone);
  CHECK(c0.dt_critical == doctest::Approx(h0.dt).epsilon(1e-12));
  CHECK(c.dt_critical < c0.dt_critical);

  // A broken bond no longer counts.
  {
    World wb = b.w;
    wb.bonds.mode[0] = static_cast<std::uint8_t>(BreakMode::tension);
    CHECK(check_time_step(wb).dt_critical == doctest::Approx(h0.dt).epsilon(1e-12));
  }

  // dt just above dt_crit: unsafe (ratio > 1), with a message; just below:
  // not unsafe, but above the safe fraction 0.5: a warning.
  b.w.config.dt = 1.01 * h.dt;
  const TimeStepCheck hi = check_time_step(b.w);
  CHECK(hi.unsafe);
  CHECK(hi.warn);
  CHECK(hi.ratio == doctest::Approx(1.01).epsilon(1e-12));
  CHECK(hi.message.find("unstable") != std::string::npos);
  b.w.config.dt = 0.99 * h.dt;
  const TimeStepCheck lo = check_time_step(b.w);
  CHECK_FALSE(lo.unsafe);
  CHECK(lo.warn);
  CHECK_FALSE(lo.message.empty());

  // The estimate bounds the pair's exact bond frequencies (contacts add to it).
  const double wmax = 2.0 / c.dt_critical;
  CHECK(std::sqrt(2.0 * b.kn / m) < wmax);
  CHECK(std::sqrt(5.0 * b.ks / m) < wmax);
  CHECK(std::sqrt(2.0 * b.kr / inertia) < wmax);
}

// The estimate handles translation and rotation separately, but a shear spring
// at a lever arm couples them: for the pair the exact shear-mode frequency is
// omega_s^2 = ks (2/m + 2 a^2 / I) = 5 ks / m, while the estimate's bond part
// is only max(2 kb / m, 2 (kr + kb a^2) / I) = max(2, 4) kb / m. Where the bond
// dominates (bonds stiffer than about 12 x the contacts for squares, 6 x for
// 2:1 halves), a dt that check_time_step calls stable is not: omega_s dt > 2.
// Fix: bound the coupled motion, omega_i^2 = 2 (kt_i / m_i + kr_i / I_i)
// (>= ks (1/m_i + a_i^2/I_i + 1/m_j + a_j^2/I_j) for every bond).
TEST_CASE("a dt that check_time_step reports stable keeps a stiff bonded pair stable") {
  Material soft{};
  soft.kn = soft.ks = 1.0;  // contacts negligible: the bond sets the step
  BondedBar b = test::bonded_bar(test::scaled_strength(35e6), 0.1, 4.0e7, 4.0e7, soft);
  const TimeStepCheck c0 = check_time_step(b.w);
  // Exact limit: leapfrog is stable for omega dt < 2, omega_max = omega_s.
  const double omega_s = std::sqrt(5.0 * b.ks / b.mass);
  b.w.config.dt = 0.95 * c0.dt_critical;
  const TimeStepCheck c = check_time_step(b.w);
  REQUIRE_FALSE(c.unsafe);  // reported stable...
  // ...so the shear mode, excited at 1e-6 m, must stay at its amplitude.
  const double amp = 1e-6, vy = amp * omega_s / 5.0;
  b.w.bodies.vy[0] = -vy;
  b.w.bodies.vy[1] = +vy;
  b.w.bodies.w[0] = b.w.bodies.w[1] = -3.0 * vy / b.s;
  double peak = 0.0;
  bool finite = true;
  try {
    for (int n = 0; n < 200 && b.w.breaks.empty(); ++n) {
      step_world(b.w);
      peak = std::fmax(peak, std::fabs(b.w.bonds.fs[0]));
    }
  } catch (const std::runtime_error&) {
    finite = false;
  }
  INFO("omega_s dt = " << omega_s * b.w.config.dt << " (stable only below 2)");
  CHECK(finite);
  CHECK(b.w.breaks.empty());
  // A stable leapfrog mode started at x = 0 has the amplitude
  // (omega dt / sin theta) A, sin(theta / 2) = omega dt / 2: 3.2 A at omega dt =
  // 1.9 (the fastest mode at 0.95 of a correct estimate); allow 10 x.
  CHECK(peak <= 10.0 * b.ks * amp);
  CHECK(omega_s * c.dt_critical <= 2.0);  // the estimate should bound the true frequency
}
