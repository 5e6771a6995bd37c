// The contact law against hand-derived answers (docs/model.md sections 2, 4).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "collide/narrowphase.hpp"
#include "scene.hpp"
#include "step/critical_dt.hpp"

using namespace breccia;
using breccia::test::square;

namespace {

// Two unit-density squares of side s approaching face to face along x.
World two_squares(double s, double v, double damp) {
  World w;
  Material m;
  m.density = 1000.0;
  m.mu = 0.0;
  const auto id = add_material(w, m);
  add_polygon_body(w, square({0.0, 0.0}, s), id);
  add_polygon_body(w, square({s + 1e-4, 0.0}, s), id);
  w.bodies.vx[0] = v;
  w.bodies.vx[1] = -v;
  w.config.damp_t = damp;
  return w;
}

struct Collision {
  double duration, v_after;
};

Collision collide(World& w) {
  std::int64_t first = -1, last = -1;
  for (int k = 0; k < 200000; ++k) {
    step_world(w);
    if (w.contacts.size() != 0) {
      if (first < 0) first = w.step;
      last = w.step;
    } else if (first >= 0) {
      break;
    }
  }
  return {static_cast<double>(last - first + 1) * w.config.dt, w.bodies.vx[1]};
}

}  // namespace

TEST_CASE("face-to-face squares: duration and rebound of the linear oscillator") {
  // Face contact: overlap area s*delta over chord s gives depth delta, so the
  // pair is a spring kn between two masses m: omega = sqrt(2 kn / m), the
  // contact lasts pi / omega and (undamped) the speed is restored exactly.
  const double s = 0.1, v = 0.5;
  World w = two_squares(s, v, 0.0);
  const double m = w.bodies.mass[0];
  const double omega = std::sqrt(2.0 * 2.0e7 / m);
  w.config.dt = (std::numbers::pi / omega) / 2000.0;
  const Collision c = collide(w);
  // The duration is counted in whole steps: error up to one step (5e-4).
  CHECK(c.duration == doctest::Approx(std::numbers::pi / omega).epsilon(1e-3));
  // Leapfrog on a linear spring conserves the shadow energy; the speed after
  // separation matches to O((omega dt)^2) ~ 2.5e-6 plus the free flight.
  CHECK(c.v_after == doctest::Approx(v).epsilon(1e-4));
}

TEST_CASE("face-to-face squares with damping: restitution from the formula") {
  // Mass-proportional damping c acts in flight too, so compare the speed just
  // after separation with the speed just before contact. In contact the
  // relative motion is x'' + c x' + omega^2 x = 0: e = exp(-c T / 2) with
  // T = pi / omega_d, omega_d = sqrt(omega^2 - c^2/4).
  const double s = 0.1, v = 0.5, c = 40.0;
  World w = two_squares(s, v, c);
  const double m = w.bodies.mass[0];
  const double omega = std::sqrt(2.0 * 2.0e7 / m);
  const double wd = std::sqrt(omega * omega - 0.25 * c * c);
  w.config.dt = (std::numbers::pi / wd) / 4000.0;
  double v_before = 0.0;
  for (int k = 0; k < 100000 && w.contacts.size() == 0; ++k) {
    v_before = -w.bodies.vx[1];
    step_world(w);
  }
  REQUIRE(w.contacts.size() > 0);
  while (w.contacts.size() > 0) step_world(w);
  const double e = w.bodies.vx[1] / v_before;
  const double expected = std::exp(-0.5 * c * std::numbers::pi / wd);
  // One step of flight damping on each side: relative error ~ 2 c dt ~ 1e-5.
  CHECK(e == doctest::Approx(expected).epsilon(2e-3));
  CHECK(e < 0.999);
}

TEST_CASE("block on an incline: sticks below atan(mu), slides with g(sin a - mu cos a) above") {
  // The incline is a horizontal frictional wall with gravity tilted by alpha.
  const double mu = 0.5, g = 9.81;
  for (const double alpha_deg : {20.0, 35.0}) {
    const double a = alpha_deg * std::numbers::pi / 180.0;
    World w;
    Material m;
    m.mu = mu;
    const auto id = add_material(w, m);
    // A flat block (0.3 x 0.05 m): a tall one rocks on the soft contact,
    // since friction acts below its centroid at the overlap's centroid.
    add_polygon_body(w, std::vector<Vec2>{{-0.15, -1e-5}, {0.15, -1e-5}, {0.15, 0.05}, {-0.15, 0.05}}, id);
    Wall floor;
    floor.normal = {0.0, 1.0};
    floor.offset = 0.0;
    floor.mu = mu;
    floor.material = id;
    w.walls.push_back(floor);
    w.config.gravity = {g * std::sin(a), -g * std::cos(a)};
    w.config.dt = 2e-5;
    // Settle under full load with damping (a sudden load would overshoot the
    // static shear force by 2x), then measure with translational damping off;
    // rotational damping stays to calm the rocking of the soft face contact,
    // and does not enter the translational answer.
    w.config.damp_t = 200.0;
    w.config.damp_r = 200.0;
    step_world(w, 20000);
    w.config.damp_t = 0.0;
    const double x0 = w.bodies.x[0], v0 = w.bodies.vx[0];
    const int n = 25000;  // 0.5 s
    step_world(w, n);
    const double t = n * w.config.dt;
    const double dx = w.bodies.x[0] - x0 - v0 * t;
    if (alpha_deg < 26.0) {
      // Sticking: only the elastic shear deflection m g sin(a) / ks ~ 1e-6 m.
      CHECK(std::fabs(dx) < 1e-5);
    } else {
      const double acc = g * (std::sin(a) - mu * std::cos(a));
      // Sliding from the start (settled while sliding): x = v0 t + a t^2 / 2
      // up to the half-step offset of leapfrog's v0, a dt / t ~ 4e-5.
      CHECK(2.0 * dx / (t * t) == doctest::Approx(acc).epsilon(1e-3));
    }
  }
}

TEST_CASE("energy-conserving law: kinetic energy restored after a frictionless oblique collision") {
  // W = kn * area(O) is a potential, so with mu = 0 and no damping the kinetic
  // energy after separation equals the energy before, to leapfrog's O((w dt)^2).
  World w;
  Material m;
  m.mu = 0.0;
  const auto id = add_material(w, m);
  Rng rng{7, 0};
  auto a = random_angular_polygon(rng, 5, 8, 0.1);
  auto b = random_angular_polygon(rng, 5, 8, 0.1);
  for (Vec2& p : b) p = p + Vec2{0.2, 0.03};
  add_polygon_body(w, a, id);
  add_polygon_body(w, b, id);
  w.bodies.vx[0] = 0.4;
  w.bodies.vx[1] = -0.4;
  w.bodies.w[1] = 2.0;
  w.config.law = ContactLaw::energy_conserving;
  w.config.dt = 1e-6;
  auto ke = [&] {
    double e = 0.0;
    for (std::size_t i = 0; i < w.bodies.size(); ++i)
      e += 0.5 * w.bodies.mass[i] * (w.bodies.vx[i] * w.bodies.vx[i] + w.bodies.vy[i] * w.bodies.vy[i]) +
           0.5 * w.bodies.inertia[i] * w.bodies.w[i] * w.bodies.w[i];
    return e;
  };
  const double e0 = ke();
  int touched = 0;
  for (int k = 0; k < 2000000; ++k) {
    step_world(w);
    if (w.contacts.size()) touched = 1;
    else if (touched) break;
  }
  REQUIRE(touched);
  // omega dt with m ~ 20 kg, k ~ kn: ~1e-3, so (omega dt)^2 ~ 1e-6; allow 1e-4.
  CHECK(ke() == doctest::Approx(e0).epsilon(1e-4));
}

TEST_CASE("degenerate overlaps give finite, bounded forces") {
  World w;
  const auto id = add_material(w, Material{});
  // contained, coincident, vertex-on-vertex, identical
  add_polygon_body(w, square({0.0, 0.0}, 0.2), id);
  add_polygon_body(w, square({0.01, 0.0}, 0.05), id);                 // inside 0
  add_polygon_body(w, square({0.2, 0.0}, 0.2), id);                   // shares an edge with 0
  add_polygon_body(w, square({0.2 + 1e-9, 0.2}, 0.2), id);            // corner on 2's corner region
  add_polygon_body(w, square({0.0, 0.0}, 0.2), id);                   // identical to 0
  w.bodies.transform_vertices(1);
  int found = 0;
  for (std::int32_t i = 0; i < 5; ++i)
    for (std::int32_t j = i + 1; j < 5; ++j) {
      ContactGeom g;
      if (!pair_geometry(w.bodies, i, j, g)) continue;
      ++found;
      CHECK(std::isfinite(g.depth));
      CHECK(std::isfinite(g.normal.x));
      CHECK(std::isfinite(g.normal.y));
      CHECK(std::fabs(length(g.normal) - 1.0) < 1e-12);
      const double lmin = kChordMinFraction * std::min(w.bodies.radius[i], w.bodies.radius[j]);
      CHECK(g.depth <= g.area / lmin * (1 + 1e-12));
    }
  CHECK(found >= 3);
  // And stepping that mess gives finite state.
  step_world(w, 10);
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    CHECK(std::isfinite(w.bodies.x[i]));
    CHECK(std::isfinite(w.bodies.w[i]));
  }
}

TEST_CASE("critical time step: two-mass spring value and the unsafe verdict") {
  World w;
  Material m;
  m.density = 1000.0;
  const auto id = add_material(w, m);
  add_polygon_body(w, square({0.0, 0.0}, 0.1), id);
  const TimeStepCheck ok = check_time_step(w);
  // Square: m = 10 kg, k = 2 * 2e7 (two contacts): omega_t^2 = 2 k / m = 8e6.
  // Rotation: I = m s^2 / 6, r^2 = s^2 / 2: omega_r^2 = 2 * 2 kn r^2 / I = 1.2 * 2e7 * 1e3 / ... larger.
  const double wt = std::sqrt(8.0e6), r2 = 0.005, inertia = 10.0 * 0.01 / 6.0;
  const double wr = std::sqrt(2.0 * 2.0 * 2.0e7 * r2 / inertia);
  CHECK(ok.dt_critical == doctest::Approx(2.0 / std::sqrt(wt * wt + wr * wr)).epsilon(1e-12));
  w.config.dt = 2.0 * ok.dt_critical;
  const TimeStepCheck bad = check_time_step(w);
  CHECK(bad.unsafe);
  CHECK(bad.message.find("unstable") != std::string::npos);
}
