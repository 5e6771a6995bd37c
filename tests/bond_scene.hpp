// Small bonded scenes shared by the bond and breakage tests: built with the
// public building functions only.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "step/build.hpp"

namespace breccia::test {

/// A bar of two squares of side s (centroids at (-s/2, 0) and (+s/2, 0)),
/// bonded along their shared edge x = 0: one base particle (id 0), bond 0
/// with i = 0, j = 1, Lb = s, anchors (+s/2, 0) in body 0 and (-s/2, 0) in
/// body 1, edge normal +x. Gravity and damping off (the World defaults).
struct BondedBar {
  World w;
  double s = 0.1;         ///< side, m
  double mass = 0.0;      ///< of one square, kg (rho s^2)
  double inertia = 0.0;   ///< of one square about its centroid, kg m^2 (m s^2 / 6)
  double kn = 0.0, ks = 0.0, kr = 0.0;  ///< bond springs, N/m, N/m, N m/rad
};

inline std::vector<Vec2> box(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

inline BondedBar bonded_bar(const BondStrength& strength, double s = 0.1, double kn = 4.0e7, double ks = 4.0e7,
                            Material mat = Material{}) {
  BondedBar b;
  b.s = s;
  const auto m = add_material(b.w, mat);
  const auto st = add_bond_strength(b.w, strength);
  const auto left = box(-s, -0.5 * s, 0.0, 0.5 * s), right = box(0.0, -0.5 * s, s, 0.5 * s);
  add_polygon_body(b.w, left, m, 0);
  add_polygon_body(b.w, right, m, 0);
  add_bond(b.w, 0, 1, {0.0, -0.5 * s}, {0.0, 0.5 * s}, kn, ks, st);
  b.mass = mat.density * s * s;
  b.inertia = b.mass * s * s / 6.0;
  b.kn = kn;
  b.ks = ks;
  b.kr = kn * s * s / 12.0;
  return b;
}

/// Strengths in the ratios of the paper's Table 2 (sigma_c = 10 sigma_t,
/// c = 75/35 sigma_t, mu_b = 1.6), scaled to sigma_t (Pa). With these ratios
/// pure tension reaches the tension cutoff before the Coulomb line (which, at
/// tau = 0, needs Fn/Lb >= c/mu_b = 1.34 sigma_t).
inline BondStrength scaled_strength(double sigma_t) {
  return BondStrength{sigma_t, 10.0 * sigma_t, 75.0 / 35.0 * sigma_t, 1.6};
}

}  // namespace breccia::test
