#include "step/weibull_strength.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "geom/polygon.hpp"
#include "geom/rng.hpp"
#include "geom/trig.hpp"

namespace breccia {
namespace {

constexpr double kLn2 = 0x1.62e42fefa39efp-1;
// "Weibull" in ASCII: the factors' stream is keyed off the generation seed.
constexpr std::uint64_t kStreamTag = 0x57656962756C6C00ull;

std::string range_error(const char* key, double v, double lo, double hi, const char* unit) {
  std::ostringstream os;
  os << key << " = " << v << " is out of range [" << lo << ", " << hi << "]" << unit;
  return os.str();
}

// x^p for x > 0 from the deterministic log and exp: the same bits with any
// libm, compiler or SIMD level (docs/determinism.md, rule 2).
double det_pow(double x, double p) { return det_exp(p * det_log(x)); }

}  // namespace

std::string weibull_error(const WeibullStrength& law) {
  if (law.modulus == 0.0) return {};  // off
  if (!(law.modulus >= kWeibullModulusMin && law.modulus <= kWeibullModulusMax))
    return range_error("weibull_modulus", law.modulus, kWeibullModulusMin, kWeibullModulusMax, "");
  const double d0 = law.reference_diameter;
  if (!(d0 >= kWeibullDiameterMin && d0 <= kWeibullDiameterMax))
    return range_error("weibull_reference_diameter_m", d0, kWeibullDiameterMin, kWeibullDiameterMax, " m");
  const double k = law.size_exponent;
  if (k >= 0.0 ? !(k <= kSizeExponentMax) : k != -1.0)
    return range_error("size_exponent", k, 0.0, kSizeExponentMax, "");
  return {};
}

std::uint64_t weibull_stream(std::uint64_t generation_seed) { return mix64(generation_seed ^ kStreamTag); }

double weibull_uniform(std::uint64_t stream, std::uint64_t bond) {
  Rng r{stream, bond};
  const std::uint64_t j = r.next_u64() >> 12;  // 52 bits: 2 j + 1 < 2^53 is exact
  return static_cast<double>(2 * j + 1) * 0x1.0p-53;
}

double weibull_median(const WeibullStrength& law, double d) {
  return det_pow(d / law.reference_diameter, -law.exponent());
}

double weibull_factor(std::uint64_t stream, std::uint64_t bond, double modulus, double median) {
  const double v = weibull_uniform(stream, bond);
  const double e = -det_log(v) / kLn2;  // -log2 v > 0: v < 1
  return median * det_pow(e, 1.0 / modulus);
}

std::vector<double> base_diameters(const World& w) {
  const Bodies& b = w.bodies;
  std::vector<double> area(b.size(), 0.0);
  for (std::size_t i = 0; i < b.size(); ++i) area[static_cast<std::size_t>(b.base[i])] += b.area[i];
  std::vector<double> d(b.size(), 0.0);
  for (std::size_t i = 0; i < b.size(); ++i)
    if (area[i] > 0.0) d[i] = equivalent_diameter(area[i]);
  return d;
}

void apply_weibull_strengths(World& w, std::span<const double> base_diameter, const WeibullStrength& law,
                             std::uint64_t stream) {
  const std::string err = weibull_error(law);
  if (!err.empty()) throw std::invalid_argument("strength law: " + err);
  if (!law.on()) return;
  const Bonds& d = w.bonds;
  // Every entry computed and checked before the world changes.
  std::vector<BondStrength> own(d.size());
  for (std::size_t b = 0; b < d.size(); ++b) {
    const auto base = static_cast<std::size_t>(d.base[b]);
    const double db = base < base_diameter.size() ? base_diameter[base] : -1.0;
    if (!(db >= kWeibullDiameterMin && db <= kWeibullDiameterMax))
      throw std::invalid_argument("strength law: " + range_error("the diameter of base particle", db,
                                                                 kWeibullDiameterMin, kWeibullDiameterMax, " m") +
                                  " (bond " + std::to_string(b) + ", base " + std::to_string(base) + ")");
    const double f = weibull_factor(stream, b, law.modulus, weibull_median(law, db));
    const auto entry = static_cast<std::size_t>(d.strength[b]);
    if (entry >= w.bond_strengths.size())
      throw std::invalid_argument("strength law: bond " + std::to_string(b) + "'s strength id is out of range");
    BondStrength s = w.bond_strengths[entry];
    s.sigma_t *= f;
    s.sigma_c *= f;
    s.cohesion *= f;
    if (!(std::isfinite(s.sigma_t) && s.sigma_t > 0.0 && std::isfinite(s.sigma_c) && s.sigma_c > 0.0 &&
          std::isfinite(s.cohesion)))
      throw std::invalid_argument("strength law: bond " + std::to_string(b) + "'s factor " + std::to_string(f) +
                                  " makes its strengths leave the range of a double");
    own[b] = s;
  }
  const auto first = static_cast<std::int32_t>(w.bond_strengths.size());
  w.bond_strengths.insert(w.bond_strengths.end(), own.begin(), own.end());
  for (std::size_t b = 0; b < d.size(); ++b) w.bonds.strength[b] = first + static_cast<std::int32_t>(b);
  invalidate_caches(w);
}

std::vector<double> strength_factors(const World& w) {
  std::vector<double> f(w.bonds.size(), 0.0);
  if (w.bond_strengths.empty()) return f;
  const double ref = w.bond_strengths[0].sigma_t;
  for (std::size_t b = 0; b < f.size(); ++b)
    f[b] = w.bond_strengths[static_cast<std::size_t>(w.bonds.strength[b])].sigma_t / ref;
  return f;
}

bool per_bond_strengths(const World& w) {
  const Bonds& d = w.bonds;
  if (d.size() == 0) return false;
  std::vector<std::uint8_t> seen(w.bond_strengths.size(), 0);
  for (std::size_t b = 0; b < d.size(); ++b) {
    auto& s = seen[static_cast<std::size_t>(d.strength[b])];
    if (s) return false;
    s = 1;
  }
  return true;
}

}  // namespace breccia
