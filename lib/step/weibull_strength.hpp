// Bond strengths with scatter and a size effect (docs/model.md section 3):
// each bond's sigma_t, sigma_c and c multiplied by one factor drawn from a
// Weibull distribution of modulus m whose median is (d/d0)^-k, d the
// equivalent diameter of the bond's grain. Applied once, after a world's
// bonds are built, by any test that wants it; off unless m > 0.
//
// Storage (docs/determinism.md): each bond gets its own entry in
// World::bond_strengths through its existing `strength` index, appended after
// the shared entries in bond order. A world without the law keeps its shared
// entries, so its checkpoint bytes and state hash are what they were; with it
// the strengths are state like any other: saved, hashed, the same after a
// restart and on every thread count (they are drawn once, serially, at set-up).
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "step/world.hpp"

namespace breccia {

/// Ranges of the law's parameters (docs/scenario.md). Below m = 0.5 the
/// factors span more than 1e60 and reach the limits of a double.
inline constexpr double kWeibullModulusMin = 0.5, kWeibullModulusMax = 100.0;
inline constexpr double kWeibullDiameterMin = 1e-6, kWeibullDiameterMax = 1e3;  ///< m, as generation.diameter_m
inline constexpr double kSizeExponentMax = 10.0;

struct WeibullStrength {
  double modulus = 0.0;             ///< Weibull modulus m; 0: the law is off
  double reference_diameter = 0.0;  ///< d0, m: the grain size whose median factor is 1
  double size_exponent = -1.0;      ///< k; < 0: 2/m, the 2D weakest-link exponent

  bool on() const { return modulus > 0.0; }
  /// k as applied.
  double exponent() const { return size_exponent < 0.0 ? 2.0 / modulus : size_exponent; }
};

/// "" when the law is off or its parameters are in range, else the first that
/// is not ("weibull_modulus = 0 is out of range [0.5, 100]").
std::string weibull_error(const WeibullStrength& law);

/// The counter stream of the factors for a generation seed: a stream of its
/// own, so that the factors are not the generation's draws.
std::uint64_t weibull_stream(std::uint64_t generation_seed);

/// The uniform variate of bond `bond`, in (0, 1): (2 j + 1) 2^-53 with j the
/// top 52 bits of output `bond` of the stream (never 0 or 1, exact).
double weibull_uniform(std::uint64_t stream, std::uint64_t bond);

/// The median factor of a grain of equivalent diameter d (m): (d/d0)^-k.
double weibull_median(const WeibullStrength& law, double d);

/// The factor of one bond by the inverse of the Weibull CDF
/// F(f) = 1 - 2^-((f/median)^m): f = median (-log2 v)^(1/m), v =
/// weibull_uniform(stream, bond) (v stands for 1 - u, which is uniform too).
/// Deterministic elementary functions only (geom/trig.hpp).
double weibull_factor(std::uint64_t stream, std::uint64_t bond, double modulus, double median);

/// The equivalent diameter sqrt(4 A / pi) of every base particle (A the sum of
/// its sub-particles' areas), indexed by base id (the id of its first body);
/// 0 for a body id that is no base's.
std::vector<double> base_diameters(const World& w);

/// Multiplies each bond's sigma_t, sigma_c and c by its factor, bond b's
/// median from base_diameter[bonds.base[b]] (m): each bond gets its own
/// strength entry (appended; mu_b kept). Apply once per world. Throws
/// std::invalid_argument naming the parameter or diameter that is out of
/// range, leaving the world unchanged; does nothing when the law is off.
void apply_weibull_strengths(World& w, std::span<const double> base_diameter, const WeibullStrength& law,
                             std::uint64_t stream);

/// Each bond's sigma_t over that of strength entry 0, the one a built
/// assembly's bonds share (protocol/assembly.cpp): with the law, the bond's
/// factor (to rounding); without it, 1 for every bond of a one-strength world.
std::vector<double> strength_factors(const World& w);

/// Whether every bond has a strength entry of its own (the law's storage).
bool per_bond_strengths(const World& w);

}  // namespace breccia
