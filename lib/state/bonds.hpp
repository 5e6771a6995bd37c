// Bonds between sub-particles of one base particle (docs/model.md section 3):
// one per shared edge, anchored at the edge midpoint in both bodies' frames.
#pragma once
#include <cstdint>
#include <vector>

#include "state/fields.hpp"

namespace breccia {

enum class BreakMode : std::uint8_t { none = 0, tension = 1, compression = 2, shear = 3 };

/// Strength of the bond material (Table 2 of the paper by default), Pa.
struct BondStrength {
  double sigma_t = 35.0e6;   ///< tensile strength (Brazilian)
  double sigma_c = 350.0e6;  ///< compressive strength (unconfined)
  double cohesion = 75.0e6;  ///< Coulomb intercept c
  double mu_b = 1.60;        ///< Coulomb coefficient
};

// The fields of Bonds, one line each (state/fields.hpp), in checkpoint order.
#define BRECCIA_BONDS_FIELDS(X)                                                \
  X(std::int32_t, i, 0, "first body, i < j")                                   \
  X(std::int32_t, j, 1, "second body")                                         \
  X(std::int32_t, base, 2, "their base particle")                              \
  X(double, aix, 3, "anchor in i's frame (relative to centroid), m")           \
  X(double, aiy, 4, "")                                                        \
  X(double, ajx, 5, "the same point in j's frame, m")                          \
  X(double, ajy, 6, "")                                                        \
  X(double, nix, 7, "edge normal from i to j in i's frame")                    \
  X(double, niy, 8, "")                                                        \
  X(double, njx, 9, "the same normal in j's frame")                            \
  X(double, njy, 10, "")                                                       \
  X(double, length, 11, "edge length Lb, m")                                   \
  X(double, kn, 12, "Kn Lb, N/m")                                              \
  X(double, ks, 13, "Ks Lb, N/m")                                              \
  X(double, kr, 14, "Ktheta = Kn Lb^3 / 12, N m/rad")                          \
  X(double, theta0, 15, "theta_j - theta_i at bonding, rad")                   \
  X(std::int32_t, strength, 16, "index into World::bond_strengths")            \
  X(std::uint8_t, mode, 17, "BreakMode; none while intact")                    \
  /* Results of the last evaluation (outputs). */                              \
  X(double, fn, 18, "N (tension +)")                                           \
  X(double, fs, 19, "N")                                                       \
  X(double, moment, 20, "N m")

struct Bonds {
  BRECCIA_BONDS_FIELDS(BRECCIA_DECLARE_FIELD)

  std::size_t size() const { return i.size(); }
  bool intact(std::size_t b) const { return mode[b] == 0; }
  /// Capacity down to size (the arrays grow by doubling while a world is built).
  void shrink_to_fit() { BRECCIA_BONDS_FIELDS(BRECCIA_SHRINK_FIELD) }
};

/// One bond failure, kept in the state so it survives checkpoints.
struct BreakEvent {
  std::int64_t step = 0;
  double time = 0.0;          ///< s
  std::int32_t bond = 0, base = 0, i = 0, j = 0;
  BreakMode mode = BreakMode::none;
  double sigma_tension = 0.0;      ///< max tensile stress at failure, Pa
  double sigma_compression = 0.0;  ///< max compressive stress, Pa
  double tau = 0.0;                ///< shear stress, Pa
  double sigma_n = 0.0;            ///< mean normal stress (compression +), Pa
};

}  // namespace breccia
