// The bond law and its failure criteria (docs/model.md section 3).
#pragma once
#include "geom/vec2.hpp"
#include "state/bonds.hpp"

namespace breccia {

/// Forces of one bond from the relative displacement of its two anchor copies.
struct BondForce {
  Vec2 point;       ///< where the force acts: midpoint of the two anchor copies, m
  Vec2 force_on_i;  ///< N (the force on j is its negative)
  double moment_on_i = 0.0;  ///< N m (on j: its negative)
  double fn = 0.0;  ///< normal force, tension positive, N
  double fs = 0.0;  ///< shear force along t, N
  double m = 0.0;   ///< bending moment, N m
};

/// dn = d . n (opening +), ds = d . t, dtheta = theta_j - theta_i - theta0 where
/// d = m_j - m_i is the gap between the anchor copies and n the mean of the two
/// bodies' copies of the edge normal. Fn = kn dn, Fs = ks ds, M = kr dtheta.
inline BondForce bond_force(Vec2 mi, Vec2 mj, Vec2 ni_world, Vec2 nj_world, double dtheta, double kn,
                            double ks, double kr) {
  BondForce f;
  Vec2 n = ni_world + nj_world;
  const double nl = length(n);
  n = nl > 0.0 ? (1.0 / nl) * n : ni_world;
  const Vec2 t = perp(n);
  const Vec2 d = mj - mi;
  f.fn = kn * dot(d, n);
  f.fs = ks * dot(d, t);
  f.m = kr * dtheta;
  f.point = 0.5 * (mi + mj);
  // An opening gap pulls i toward j: the force on i points along +n.
  f.force_on_i = f.fn * n + f.fs * t;
  f.moment_on_i = f.m;
  return f;
}

/// Beam stresses on the bond's cross-section (unit thickness), Pa.
struct BondStress {
  double sigma_n;            ///< mean normal stress, compression +
  double sigma_tension;      ///< Fn/Lb + 6|M|/Lb^2
  double sigma_compression;  ///< -Fn/Lb + 6|M|/Lb^2
  double tau;                ///< |Fs|/Lb
};

inline BondStress bond_stress(double fn, double fs, double m, double lb) {
  const double bend = 6.0 * (m < 0.0 ? -m : m) / (lb * lb);
  return {-fn / lb, fn / lb + bend, -fn / lb + bend, (fs < 0.0 ? -fs : fs) / lb};
}

/// The first criterion met, in the order tension, compression, shear; none if intact.
inline BreakMode bond_failure(const BondStress& s, const BondStrength& k) {
  if (s.sigma_tension >= k.sigma_t) return BreakMode::tension;
  if (s.sigma_compression >= k.sigma_c) return BreakMode::compression;
  // tau > 0: an unloaded bond of zero cohesion does not fail in shear.
  if (s.tau > 0.0 && s.tau >= k.cohesion + k.mu_b * s.sigma_n) return BreakMode::shear;
  return BreakMode::none;
}

}  // namespace breccia
