// Failure of one bond by each mode of docs/model.md section 3 under quasi-static
// loading of a two-square bar (tests/bond_scene.hpp), against the beam formulas:
// tension at Fn = sigma_t Lb, bending at |M| = sigma_t Lb^2 / 6, compression at
// Fn = -sigma_c Lb, shear at tau = c + mu_b sigma_n.
//
// Loading: a staircase of equal increments, each held long enough for the
// (over-damped) bar to settle. The failure load L* is placed half-way between
// two levels (increment d = L* / (N + 0.5)), so "breaks within one load
// increment" means: the break happens while the first level >= L* is applied,
// i.e. L_applied - d < L* <= L_applied, and the bond force recorded at failure
// lies between L* and L_applied (no overshoot: mass-proportional damping with
// a damping ratio >= 1 in every excited mode makes the step response monotone).
#include <doctest/doctest.h>

#include <cmath>
#include <functional>

#include "bond_scene.hpp"
#include "force/bond_law.hpp"

using namespace breccia;
using test::BondedBar;

namespace {

constexpr double kS = 1.0e5;  // sigma_t, Pa: failure displacements ~ 2.5e-3 s, small

struct Staircase {
  double applied = 0.0;  // load level when the bond broke
  int level = 0;         // 1-based level index of the break
  bool broke = false;
  double fx0_at_break = 0.0, fy0_at_break = 0.0, tq0_at_break = 0.0;  // total force on body 0
};

// Applies level k * inc for k = 1..max_levels, `hold` steps each, until the
// first break event; the step of the break is the last one taken. The load is
// set before every step (so that it may follow the bar's orientation).
Staircase run_staircase(BondedBar& b, double inc, int max_levels, int hold,
                        const std::function<void(World&, double)>& set_load) {
  Staircase r;
  for (int k = 1; k <= max_levels && !r.broke; ++k) {
    for (int n = 0; n < hold; ++n) {
      set_load(b.w, k * inc);
      step_world(b.w);
      if (!b.w.breaks.empty()) {
        r.broke = true;
        r.applied = k * inc;
        r.level = k;
        r.fx0_at_break = b.w.bodies.fx[0];
        r.fy0_at_break = b.w.bodies.fy[0];
        r.tq0_at_break = b.w.bodies.tq[0];
        break;
      }
    }
  }
  return r;
}

// The event's stresses are the beam formulas of the bond's recorded forces
// (bond_stress, independently restated here), and its ids are the bar's.
void check_event_bookkeeping(const BondedBar& b, BreakMode mode) {
  REQUIRE(b.w.breaks.size() == 1);
  const BreakEvent& e = b.w.breaks[0];
  const Bonds& d = b.w.bonds;
  CHECK(e.mode == mode);
  CHECK(d.mode[0] == static_cast<std::uint8_t>(mode));
  CHECK(e.bond == 0);
  CHECK(e.base == 0);
  CHECK(e.i == 0);
  CHECK(e.j == 1);
  CHECK(e.step == b.w.step - 1);  // the step just taken
  // time = step * dt, accumulated by repeated addition: relative error at
  // most steps x eps = 3e4 x 1.1e-16 = 3.3e-12; 1e-10.
  CHECK(e.time == doctest::Approx(static_cast<double>(e.step) * b.w.config.dt).epsilon(1e-10));
  const double lb = b.s, fn = d.fn[0], fs = d.fs[0], m = d.moment[0];
  // Same formulas, same operations: agreement to a few ulps (1e-12 relative of sigma_t).
  const double tol = 1e-12 * kS;
  CHECK(std::fabs(e.sigma_n - (-fn / lb)) <= tol);
  CHECK(std::fabs(e.sigma_tension - (fn / lb + 6.0 * std::fabs(m) / (lb * lb))) <= tol);
  CHECK(std::fabs(e.sigma_compression - (-fn / lb + 6.0 * std::fabs(m) / (lb * lb))) <= tol);
  CHECK(std::fabs(e.tau - std::fabs(fs) / lb) <= tol);
}

}  // namespace

TEST_CASE("pure tension: breaks in tension at Fn = sigma_t Lb within one load increment") {
  BondedBar b = test::bonded_bar(test::scaled_strength(kS));
  // Normal mode of the pair: omega_n = sqrt(2 kn / m) = 1789 1/s. Damping
  // c_t = 4000 1/s gives a damping ratio c / (2 omega_n) = 1.12 (monotone
  // response); slow time constant 1 / (omega_n (zeta - sqrt(zeta^2 - 1))) = 0.9 ms.
  b.w.config.dt = 2e-5;  // omega_n dt = 0.036; check_time_step ratio 0.04
  b.w.config.damp_t = 4000.0;
  b.w.config.damp_r = 4000.0;
  const double target = kS * b.s;  // Fn* = sigma_t Lb = 1e4 N
  const int n_below = 60;
  const double inc = target / (n_below + 0.5);
  const int hold = 500;  // 10 ms = 11 slow time constants: residual e^-11 of an increment
  const Staircase r = run_staircase(b, inc, 200, hold, [](World& w, double f) {
    w.bodies.ex[0] = -f;  // pull the halves apart
    w.bodies.ex[1] = +f;
  });
  REQUIRE(r.broke);
  check_event_bookkeeping(b, BreakMode::tension);
  const BreakEvent& e = b.w.breaks[0];
  CHECK(r.level == n_below + 1);
  CHECK(r.applied - inc < target);
  CHECK(target <= r.applied);
  // The recorded normal force: at least the cutoff (the criterion), at most the
  // applied load (no overshoot). Pure tension: no moment, no shear (symmetric
  // loading along the bar's axis through both centroids and the anchor).
  CHECK(e.sigma_tension >= kS);
  CHECK(b.w.bonds.fn[0] <= r.applied);
  CHECK(std::fabs(b.w.bonds.moment[0]) <= 1e-9 * target * b.s);
  CHECK(e.tau <= 1e-9 * kS);
  CHECK(e.sigma_n == doctest::Approx(-e.sigma_tension).epsilon(1e-9));
  // A failing bond carries nothing from the step it fails: the halves are
  // apart (no contact), so the force on body 0 is exactly its external load.
  CHECK(r.fx0_at_break == -r.applied);
  CHECK(r.fy0_at_break == 0.0);
  // Broken for good: the pulled halves separate and stay separate.
  const double gap0 = b.w.bodies.x[1] - b.w.bodies.x[0];
  step_world(b.w, 200);
  CHECK(b.w.breaks.size() == 1);
  CHECK(b.w.bodies.x[1] - b.w.bodies.x[0] > gap0);
}

TEST_CASE("pure bending: breaks in tension at |M| = sigma_t Lb^2 / 6 within one load increment") {
  BondedBar b = test::bonded_bar(test::scaled_strength(kS));
  // Opposite torques excite only the antisymmetric rotation mode (theta_0 =
  // -theta_1, no shear: ds = y1 - y0 - (theta0 + theta1) s/2 = 0), omega_r =
  // sqrt(2 kr / I) = sqrt(kn / m) = 1265 1/s; c_r = 2800 gives zeta = 1.1 and a
  // slow time constant of 1.2 ms.
  b.w.config.dt = 2e-5;
  b.w.config.damp_t = 4000.0;
  b.w.config.damp_r = 2800.0;
  const double target = kS * b.s * b.s / 6.0;  // M* = 166.7 N m
  const int n_below = 60;
  const double inc = target / (n_below + 0.5);
  const int hold = 700;  // 14 ms = 11 slow time constants
  const Staircase r = run_staircase(b, inc, 200, hold, [](World& w, double t) {
    w.bodies.et[0] = -t;
    w.bodies.et[1] = +t;  // dtheta = theta_1 - theta_0 > 0, so M = kr dtheta > 0
  });
  REQUIRE(r.broke);
  check_event_bookkeeping(b, BreakMode::tension);
  const BreakEvent& e = b.w.breaks[0];
  CHECK(r.level == n_below + 1);
  CHECK(r.applied - inc < target);
  CHECK(target <= r.applied);
  // |M| at failure: sigma_tension = Fn/Lb + 6|M|/Lb^2 >= sigma_t, and Fn is only
  // the second-order opening of rotating faces, |dn| <= s phi^2 / 2 with phi =
  // M / (2 kr) = 2.5e-3 rad: |Fn| / Lb <= kn phi^2 / 2 = 125 Pa = 1.25e-3
  // sigma_t (the halves are free to slide apart, so it is smaller still). So
  // M* (1 - 2e-3) <= |M| <= applied torque (no overshoot).
  const double m = b.w.bonds.moment[0];
  CHECK(m > 0.0);
  CHECK(m >= target * (1.0 - 2e-3));
  CHECK(m <= r.applied);
  CHECK(std::fabs(b.w.bonds.fn[0]) / b.s <= 2e-3 * kS);
  CHECK(e.sigma_tension >= kS);
  CHECK(e.tau <= 1e-6 * kS);  // no shear in this mode (round-off of the symmetric motion)
  // The bond's moment is gone from the failing step on: body 0 feels only its
  // external torque (the halves, rotated apart at their tips, may touch from
  // the next step on, not in this one: the pair was excluded while bonded).
  CHECK(r.tq0_at_break == -r.applied);
}

TEST_CASE("pure compression: breaks in compression at Fn = -sigma_c Lb within one load increment") {
  // sigma_c = 3 sigma_t here. Under pure compression tau = 0 < c + mu_b
  // sigma_n (sigma_n > 0) and sigma_tension = Fn/Lb < 0: only the cap can fail.
  BondStrength st = test::scaled_strength(kS);
  st.sigma_c = 3.0 * kS;
  BondedBar b = test::bonded_bar(st);
  b.w.config.dt = 2e-5;
  b.w.config.damp_t = 4000.0;  // as for tension: zeta = 1.12 in the normal mode
  b.w.config.damp_r = 4000.0;
  const double target = st.sigma_c * b.s;  // |Fn*| = 3e4 N
  const int n_below = 60;
  const double inc = target / (n_below + 0.5);
  const Staircase r = run_staircase(b, inc, 200, 500, [](World& w, double f) {
    w.bodies.ex[0] = +f;  // push the halves together (bonded pairs make no contact)
    w.bodies.ex[1] = -f;
  });
  REQUIRE(r.broke);
  check_event_bookkeeping(b, BreakMode::compression);
  const BreakEvent& e = b.w.breaks[0];
  CHECK(r.level == n_below + 1);
  CHECK(r.applied - inc < target);
  CHECK(target <= r.applied);
  CHECK(e.sigma_compression >= st.sigma_c);
  CHECK(-b.w.bonds.fn[0] <= r.applied);
  CHECK(e.sigma_n == doctest::Approx(e.sigma_compression).epsilon(1e-9));
  CHECK(e.sigma_tension < 0.0);
  CHECK(e.tau <= 1e-9 * kS);
  // The halves overlap by |Fn| / kn = 7.5e-4 m at failure. The pair was
  // excluded from contact during this step, so body 0 feels only its load;
  // from the next step they are in contact and pushed apart by the contact law.
  CHECK(r.fx0_at_break == r.applied);
  step_world(b.w);
  CHECK(b.w.contacts.size() == 1);
}

TEST_CASE("shear under a given normal compression: breaks in shear at tau = c + mu_b sigma_n") {
  BondStrength st = test::scaled_strength(kS);  // c = 2.14e5 Pa, mu_b = 1.6, sigma_c = 1e6 Pa
  BondedBar b = test::bonded_bar(st);
  // Shear mode (y_1 = -y_0, theta_0 = theta_1 = -3 y_1 / s): omega_s =
  // sqrt(5 ks / m) = 2828 1/s. Equal c_t = c_r = 6000 is mass-proportional
  // damping of every mode: zeta = 1.06 (shear), 1.68 (normal), 2.4 (rotation).
  b.w.config.dt = 2e-5;
  b.w.config.damp_t = 6000.0;
  b.w.config.damp_r = 6000.0;
  const double sigma_n = 1.0 * kS;  // given mean normal stress
  const double p = sigma_n * b.s;   // normal load 1e4 N
  const double s = b.s;
  // Loads follow the bar (the frame of body 0: the bond normal n and t =
  // perp(n)). World-fixed compressive loads would make the free bar unstable
  // in rigid rotation (a rotation alpha offsets the two thrusts by s alpha: a
  // couple P s alpha that turns it further) and tilt the loads off the bond.
  // Shear forces +-Q on the centroids form a couple Q s; the torques -Q s/2 on
  // each half cancel it and leave the bond in pure shear (each half's moment
  // balance about its centroid: Q s/2 + M + et = 0 with M = 0).
  auto load = [p, s](World& w, double q) {
    const Vec2 n{w.bodies.qc[0], w.bodies.qs[0]}, t = perp(n);
    const Vec2 f0 = p * n - q * t;  // on body 0: pushed toward body 1, sheared along -t
    w.bodies.ex[0] = f0.x;
    w.bodies.ey[0] = f0.y;
    w.bodies.ex[1] = -f0.x;
    w.bodies.ey[1] = -f0.y;
    w.bodies.et[0] = -0.5 * q * s;
    w.bodies.et[1] = -0.5 * q * s;
  };
  // Settle the compression: 20 ms = 11.8 slow time constants of the normal
  // mode (1.7 ms at zeta = 1.68): residual e^-11.8 = 7.5e-6 of the load.
  for (int n = 0; n < 1000; ++n) {
    load(b.w, 0.0);
    step_world(b.w);
  }
  REQUIRE(b.w.breaks.empty());
  CHECK(-b.w.bonds.fn[0] == doctest::Approx(p).epsilon(1e-4));
  const double target = (st.cohesion + st.mu_b * sigma_n) * b.s;  // Fs* = 3.74e4 N
  const int n_below = 60;
  const double inc = target / (n_below + 0.5);
  const Staircase r = run_staircase(b, inc, 200, 500, load);
  REQUIRE(r.broke);
  check_event_bookkeeping(b, BreakMode::shear);
  const BreakEvent& e = b.w.breaks[0];
  CHECK(r.level == n_below + 1);
  CHECK(r.applied - inc < target);
  CHECK(target <= r.applied);
  // The criterion, exactly as stated, at the recorded stresses, and the
  // normal stress still the given one: second-order effects of the shear
  // displacement (ds = Q / ks = 9e-4 m, rotation of the faces ~ M / kr) change
  // it by well under 1e-3 sigma_n.
  CHECK(e.tau >= st.cohesion + st.mu_b * e.sigma_n);
  CHECK(e.sigma_n == doctest::Approx(sigma_n).epsilon(1e-3));
  CHECK(b.w.bonds.fs[0] > 0.0);                     // j displaced along +t
  CHECK(b.w.bonds.fs[0] <= r.applied * (1.0 + 1e-3));  // no overshoot (zeta >= 1), 1e-3 for 2nd-order terms
  CHECK(e.sigma_tension < st.sigma_t);
  CHECK(e.sigma_compression < st.sigma_c);
  // The moment stays small: |M| <= p * ds (the couple of the normal loads over
  // the shear offset of the centroids) = 1e4 N x 1e-3 m = 10 N m.
  CHECK(std::fabs(b.w.bonds.moment[0]) <= 10.0);
}

TEST_CASE("bond_failure: the order tension, compression, shear, and the boundary values") {
  // Direct checks of the law on hand-made stresses (independent of the step).
  const BondStrength k{10.0, 20.0, 5.0, 0.5};
  CHECK(bond_failure({0.0, 10.0, 0.0, 0.0}, k) == BreakMode::tension);      // >= cutoff
  CHECK(bond_failure({0.0, 9.999, 0.0, 0.0}, k) == BreakMode::none);
  CHECK(bond_failure({0.0, 10.0, 20.0, 100.0}, k) == BreakMode::tension);   // tension first
  CHECK(bond_failure({4.0, 0.0, 20.0, 100.0}, k) == BreakMode::compression);
  CHECK(bond_failure({4.0, 0.0, 0.0, 7.0}, k) == BreakMode::shear);         // 7 >= 5 + 0.5 * 4
  CHECK(bond_failure({4.0, 0.0, 0.0, 6.999}, k) == BreakMode::none);
  // Tension lowers the Coulomb limit: sigma_n = -4 gives 5 - 2 = 3.
  CHECK(bond_failure({-4.0, 4.0, -4.0, 3.0}, k) == BreakMode::shear);
  // Beam stresses: Fn = 2 N, Fs = -3 N, M = -0.5 N m on Lb = 1 m.
  const BondStress s = bond_stress(2.0, -3.0, -0.5, 1.0);
  CHECK(s.sigma_n == -2.0);
  CHECK(s.sigma_tension == 2.0 + 3.0);
  CHECK(s.sigma_compression == -2.0 + 3.0);
  CHECK(s.tau == 3.0);
}

TEST_CASE("a bond made between turned bodies is unloaded at rest and fails in tension at sigma_t Lb") {
  // The bar of the tension test turned by alpha = 0.6 rad, with each body's
  // frame turned too (theta_0 = 0.6, theta_1 = 0.6 + 2 pi: the same
  // orientation, a different accumulated angle), so add_bond must store the
  // anchors and normals in the body frames and theta0 = 2 pi.
  const double alpha = 0.6, s = 0.1;
  const Rot q{std::cos(alpha), std::sin(alpha)};
  World w;
  const auto m = add_material(w, Material{});
  const auto st = add_bond_strength(w, test::scaled_strength(kS));
  for (const double x0 : {-s, 0.0}) {
    auto p = test::box(x0, -0.5 * s, x0 + s, 0.5 * s);
    for (Vec2& v : p) v = rotate(q, v);
    add_polygon_body(w, p, m, 0);
  }
  Bodies& b = w.bodies;
  for (int i = 0; i < 2; ++i) {
    b.qc[i] = q.c;
    b.qs[i] = q.s;
    b.theta[i] = alpha + (i == 1 ? 2.0 * M_PI : 0.0);
    for (int k = b.vbegin[i]; k < b.vbegin[i] + b.vcount[i]; ++k) b.local[k] = rotate_inv(q, b.local[k]);
  }
  invalidate_caches(w);
  add_bond(w, 1, 0, rotate(q, {0.0, 0.5 * s}), rotate(q, {0.0, -0.5 * s}), 4.0e7, 4.0e7, st);  // i > j, edge reversed
  const Bonds& d = w.bonds;
  CHECK(d.i[0] == 0);
  CHECK(d.j[0] == 1);
  // In body 0's frame the anchor is (+s/2, 0) and the normal +x (1e-15: one rotation).
  CHECK(d.aix[0] == doctest::Approx(0.5 * s).epsilon(1e-14));
  CHECK(std::fabs(d.aiy[0]) <= 1e-15);
  CHECK(d.ajx[0] == doctest::Approx(-0.5 * s).epsilon(1e-14));
  CHECK(d.nix[0] == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(d.njx[0] == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(d.theta0[0] == doctest::Approx(2.0 * M_PI).epsilon(1e-15));
  // At rest: the bond carries nothing (round-off of the anchor copies, 1e-17 m x kn).
  w.config.dt = 2e-5;
  w.config.damp_t = w.config.damp_r = 4000.0;
  step_world(w);
  CHECK(std::fabs(d.fn[0]) <= 1e-6);
  CHECK(std::fabs(d.fs[0]) <= 1e-6);
  CHECK(std::fabs(d.moment[0]) <= 1e-9);
  // Tension along the turned axis: as in the tension test.
  const double target = kS * s;
  const int n_below = 60;
  const double inc = target / (n_below + 0.5);
  int level = 0;
  for (int k = 1; k <= 200 && w.breaks.empty(); ++k) {
    const Vec2 f = (k * inc) * Vec2{q.c, q.s};
    b.ex[0] = -f.x;
    b.ey[0] = -f.y;
    b.ex[1] = f.x;
    b.ey[1] = f.y;
    for (int n = 0; n < 500 && w.breaks.empty(); ++n) step_world(w);
    level = k;
  }
  REQUIRE(w.breaks.size() == 1);
  CHECK(w.breaks[0].mode == BreakMode::tension);
  CHECK(level == n_below + 1);
  CHECK(w.breaks[0].sigma_tension >= kS);
  CHECK(w.breaks[0].sigma_tension * s <= level * inc);
}
