// Free flight of an intact bonded particle: a random polygon split by Voronoi
// into 3-5 bonded parts, launched with a translation and a spin as one rigid
// body (no contacts, no damping, no gravity), moves and spins as one rigid
// body: its centre of mass moves at the launch velocity, and the parts keep
// their mutual distances and relative angles within a bound derived below.
//
// Bound (energy and angular momentum). Let the parts have masses m_i, inertias
// I_i, centroid offsets r_i from the centre of mass, J = sum m_i |r_i|^2. The
// launch is a rigid spin w0 with unstretched bonds: U = 0, E_rel = L^2 /
// (2 I0), I0 = sum I_i + J. Both E and L are conserved, and for a given L the
// kinetic energy about the centre of mass is at least L^2 / (2 I) (I the
// current moment of inertia), so the bond energy is
//   U <= L^2/2 (1/I0 - 1/I) <= (w0^2 / 2) dI,
//   dI = sum m_i (2 r_i . u_i + |u_i|^2) <= 2 sqrt(J) q + q^2,
// with u_i, phi_i the deformation (displacement and rotation of the parts
// from the best-fitting rigid placement) and q^2 = sum m_i |u_i|^2 + I_i phi_i^2
// (Cauchy-Schwarz). On the other side U >= omega_1^2 q^2 / 2, omega_1 the
// lowest non-zero eigenfrequency of the bonded particle (from its linearised
// bond stiffness K and mass matrix, computed here). Adding the leapfrog energy
// error eps = E_rel (w0 dt)^2 (its shadow energy differs from E by O(dt^2)):
//   (omega_1^2 - w0^2) q^2 - 2 w0^2 sqrt(J) q - 2 eps <= 0,
// which bounds q; then |change of the distance between centroids p, q| <=
// |u_p| + |u_q| <= q (1/sqrt(m_p) + 1/sqrt(m_q)), and |change of theta_p -
// theta_q| <= q (1/sqrt(I_p) + 1/sqrt(I_q)). The leading term is the
// centrifugal stretch 2 m w0^2 r / k: mass x w0^2 x lever over the stiffness
// omega_1^2 m, doubled because the load is applied suddenly.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "geom/generate.hpp"
#include "geom/polygon.hpp"
#include "geom/rng.hpp"
#include "geom/split.hpp"
#include "step/build.hpp"
#include "step/critical_dt.hpp"

using namespace breccia;

namespace {

struct Modes {
  double omega_1 = 0.0;    // lowest non-zero, 1/s
  double omega_max = 0.0;  // highest, 1/s
};

// Linearised bond stiffness of the particle at its bonding configuration
// (angles 0: the stored frames are world frames): per bond the gap d =
// u_j + theta_j perp(a_j) - u_i - theta_i perp(a_i), dn = d . n, ds = d . t,
// dtheta = theta_j - theta_i; U = (kn dn^2 + ks ds^2 + kr dtheta^2) / 2.
Modes bonded_modes(const World& w) {
  const auto n = static_cast<int>(w.bodies.size());
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(3 * n, 3 * n), m = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (int i = 0; i < n; ++i) {
    m(3 * i, 3 * i) = m(3 * i + 1, 3 * i + 1) = w.bodies.mass[i];
    m(3 * i + 2, 3 * i + 2) = w.bodies.inertia[i];
  }
  const Bonds& d = w.bonds;
  for (std::size_t b = 0; b < d.size(); ++b) {
    const int i = d.i[b], j = d.j[b];
    const Vec2 nn{d.nix[b], d.niy[b]}, t = perp(nn);
    const Vec2 pai = perp(Vec2{d.aix[b], d.aiy[b]}), paj = perp(Vec2{d.ajx[b], d.ajy[b]});
    auto add = [&](Vec2 dir, double kk) {
      Eigen::VectorXd g = Eigen::VectorXd::Zero(3 * n);
      g(3 * j) = dir.x;
      g(3 * j + 1) = dir.y;
      g(3 * j + 2) = dot(dir, paj);
      g(3 * i) = -dir.x;
      g(3 * i + 1) = -dir.y;
      g(3 * i + 2) = -dot(dir, pai);
      k += kk * g * g.transpose();
    };
    add(nn, d.kn[b]);
    add(t, d.ks[b]);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(3 * n);
    g(3 * j + 2) = 1.0;
    g(3 * i + 2) = -1.0;
    k += d.kr[b] * g * g.transpose();
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(k, m);
  const Eigen::VectorXd ev = es.eigenvalues();  // ascending omega^2
  Modes r;
  // Three rigid modes (eigenvalues ~ 0 up to round-off of K, ~1e-9 of the
  // largest); a connected particle has exactly three.
  r.omega_1 = std::sqrt(std::fmax(ev(3), 0.0));
  r.omega_max = std::sqrt(ev(3 * n - 1));
  CHECK(std::fabs(ev(2)) <= 1e-9 * ev(3 * n - 1));
  return r;
}

}  // namespace

TEST_CASE("an intact bonded particle in free flight moves and spins as one rigid body") {
  for (int parts_wanted = 3; parts_wanted <= 5; ++parts_wanted) {
    CAPTURE(parts_wanted);
    World w;
    const auto mat = add_material(w, Material{});
    add_bond_strength(w, BondStrength{});  // paper strengths: nothing breaks here
    Rng rng{77 + static_cast<std::uint64_t>(parts_wanted), 1};
    const auto base = random_angular_polygon(rng, 6, 10, 0.1);
    const auto parts = split_voronoi(base, parts_wanted, rng);
    REQUIRE(static_cast<int>(parts.size()) == parts_wanted);
    BondSpec spec;
    spec.min_edge_fraction = 0.0;  // every shared edge bonded: one connected particle
    add_base_particle(w, parts, mat, spec);
    const int n = static_cast<int>(w.bodies.size());
    Bodies& b = w.bodies;
    const Modes md = bonded_modes(w);
    REQUIRE(md.omega_1 > 0.0);

    // Launch: rigid motion, V = (0.3, -0.2) m/s, w0 = 20 rad/s about the centre of mass.
    const Vec2 v0{0.3, -0.2};
    const double w0 = 20.0;
    double mass = 0.0;
    Vec2 com{0.0, 0.0};
    for (int i = 0; i < n; ++i) {
      mass += b.mass[i];
      com = com + b.mass[i] * Vec2{b.x[i], b.y[i]};
    }
    com = (1.0 / mass) * com;
    double jsum = 0.0, i0 = 0.0;
    for (int i = 0; i < n; ++i) {
      const Vec2 r = Vec2{b.x[i], b.y[i]} - com;
      const Vec2 v = v0 + w0 * perp(r);
      b.vx[i] = v.x;
      b.vy[i] = v.y;
      b.w[i] = w0;
      jsum += b.mass[i] * dot(r, r);
      i0 += b.inertia[i];
    }
    i0 += jsum;
    // dt: 0.1 of the leapfrog limit 2 / omega_max of the bonded modes.
    w.config.dt = 0.2 / md.omega_max;
    CHECK_FALSE(check_time_step(w).warn);
    const double dt = w.config.dt;

    // The bound of the header.
    const double e_rel = 0.5 * i0 * w0 * w0;
    const double eps = e_rel * (w0 * dt) * (w0 * dt);
    const double a = md.omega_1 * md.omega_1 - w0 * w0;
    const double bq = w0 * w0 * std::sqrt(jsum);
    const double qmax = (bq + std::sqrt(bq * bq + 2.0 * eps * a)) / a;

    std::vector<double> d0(n * n), th0(n);
    auto dist = [&](int p, int q) { return std::hypot(b.x[p] - b.x[q], b.y[p] - b.y[q]); };
    for (int p = 0; p < n; ++p)
      for (int q = 0; q < n; ++q) d0[p * n + q] = dist(p, q);
    double worst_d = 0.0, worst_ratio_d = 0.0, worst_ratio_th = 0.0;
    const int steps = static_cast<int>(1.5 * 2.0 * M_PI / w0 / dt);  // 1.5 turns
    for (int s = 1; s <= steps; ++s) {
      step_world(w);
      if (s % 16 != 0 && s != steps) continue;
      for (int p = 0; p < n; ++p)
        for (int q = p + 1; q < n; ++q) {
          const double dd = std::fabs(dist(p, q) - d0[p * n + q]);
          const double bd = qmax * (1.0 / std::sqrt(b.mass[p]) + 1.0 / std::sqrt(b.mass[q]));
          const double dth = std::fabs(b.theta[p] - b.theta[q]);
          const double bth = qmax * (1.0 / std::sqrt(b.inertia[p]) + 1.0 / std::sqrt(b.inertia[q]));
          worst_d = std::fmax(worst_d, dd);
          worst_ratio_d = std::fmax(worst_ratio_d, dd / bd);
          worst_ratio_th = std::fmax(worst_ratio_th, dth / bth);
        }
    }
    INFO("omega_1 " << md.omega_1 << " qmax " << qmax << " worst drift " << worst_d << " m");
    CHECK(w.breaks.empty());
    CHECK(w.contacts.size() == 0);  // bonded pairs are never contacts
    CHECK(worst_ratio_d <= 1.0);
    CHECK(worst_ratio_th <= 1.0);
    // The bound is tight enough to matter: below 1e-3 of the particle size
    // (0.1 m), where a wrong frame or sign in the bond law would give O(size).
    CHECK(qmax * 2.0 / std::sqrt(*std::min_element(b.mass.begin(), b.mass.end())) < 1e-4);
    // The centre of mass moves at V: internal forces cancel in pairs; the
    // residual is round-off of sum m_i v_i (~1e-16 relative per step over
    // ~1e4 steps on a 0.3 m path): 1e-9 m.
    Vec2 c{0.0, 0.0};
    for (int i = 0; i < n; ++i) c = c + b.mass[i] * Vec2{b.x[i], b.y[i]};
    c = (1.0 / mass) * c;
    const Vec2 expect = com + (static_cast<double>(steps) * dt) * v0;
    CHECK(length(c - expect) <= 1e-9);
    // The spin: every part turned by w0 t. The particle's rate L / I differs
    // from w0 by at most w0 dI / I0 with dI <= 2 sqrt(J) q + q^2, and a part
    // turns off its particle's frame by at most q / sqrt(I_i).
    const double t = static_cast<double>(steps) * dt;
    const double di = 2.0 * std::sqrt(jsum) * qmax + qmax * qmax;
    for (int i = 0; i < n; ++i)
      CHECK(std::fabs(b.theta[i] - w0 * t) <= w0 * t * di / i0 + qmax / std::sqrt(b.inertia[i]));
    // Angular momentum about the centre of mass, sum m x_n x v_(n+1/2) + I w:
    // leapfrog conserves it exactly for internal forces that cancel in pairs
    // at a common point (the bond's), so only round-off remains: 1e-9 relative.
    double l = 0.0;
    for (int i = 0; i < n; ++i) {
      const Vec2 r = Vec2{b.x[i], b.y[i]} - c, v = Vec2{b.vx[i], b.vy[i]} - v0;
      l += b.mass[i] * cross(r, v) + b.inertia[i] * b.w[i];
    }
    CHECK(l == doctest::Approx(i0 * w0).epsilon(1e-9));
  }
}
