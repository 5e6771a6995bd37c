// Bonds between sub-particles of one base particle (docs/model.md section 3):
// one per shared edge, anchored at the edge midpoint in both bodies' frames.
#pragma once
#include <cstdint>
#include <vector>

namespace breccia {

enum class BreakMode : std::uint8_t { none = 0, tension = 1, compression = 2, shear = 3 };

/// Strength of the bond material (Table 2 of the paper by default), Pa.
struct BondStrength {
  double sigma_t = 35.0e6;   ///< tensile strength (Brazilian)
  double sigma_c = 350.0e6;  ///< compressive strength (unconfined)
  double cohesion = 75.0e6;  ///< Coulomb intercept c
  double mu_b = 1.60;        ///< Coulomb coefficient
};

struct Bonds {
  std::vector<std::int32_t> i, j, base;  ///< bodies (i < j) and their base particle
  std::vector<double> aix, aiy;          ///< anchor in i's frame (relative to centroid), m
  std::vector<double> ajx, ajy;          ///< the same point in j's frame, m
  std::vector<double> nix, niy;          ///< edge normal from i to j in i's frame
  std::vector<double> njx, njy;          ///< the same normal in j's frame
  std::vector<double> length;            ///< edge length Lb, m
  std::vector<double> kn, ks;            ///< Kn Lb and Ks Lb, N/m
  std::vector<double> kr;                ///< Ktheta = Kn Lb^3 / 12, N m/rad
  std::vector<double> theta0;            ///< theta_j - theta_i at bonding, rad
  std::vector<std::int32_t> strength;    ///< index into World::bond_strengths
  std::vector<std::uint8_t> mode;        ///< BreakMode; none while intact
  // Results of the last evaluation (outputs).
  std::vector<double> fn, fs, moment;    ///< N (tension +), N, N m

  std::size_t size() const { return i.size(); }
  bool intact(std::size_t b) const { return mode[b] == 0; }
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
