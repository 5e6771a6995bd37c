// Contact material: stiffness and friction of a pair (docs/model.md section 2).
#pragma once
#include <cstdint>

namespace breccia {

struct Material {
  double density = 2500.0;  ///< kg/m^3
  double kn = 2.0e7;        ///< normal contact stiffness, N/m (per unit thickness)
  double ks = 2.0e7;        ///< shear contact stiffness, N/m
  double mu = 0.5;          ///< Coulomb friction coefficient, -
};

/// Pair properties: harmonic-mean style series springs would double-count for
/// identical materials; the paper gives one value, so a pair uses the smaller
/// stiffness and the smaller friction of its two materials (docs/model.md).
struct PairMaterial {
  double kn, ks, mu;
};
inline PairMaterial combine(const Material& a, const Material& b) {
  return {a.kn < b.kn ? a.kn : b.kn, a.ks < b.ks ? a.ks : b.ks, a.mu < b.mu ? a.mu : b.mu};
}

}  // namespace breccia
