// Bond strengths with scatter and a size effect (lib/step/weibull_strength.hpp,
// docs/model.md section 3): the drawn factors against the Weibull CDF
// (Kolmogorov-Smirnov at the 1 % level), the median's scaling with grain
// size, the same bits on every thread count and SIMD level and through a
// checkpoint, and the law off leaving every hash as it was.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "format/checkpoint.hpp"
#include "format/protocol_blob.hpp"
#include "format/state_hash.hpp"
#include "protocol/assembly.hpp"
#include "protocol/biaxial.hpp"
#include "simd_levels.hpp"
#include "state/parallel.hpp"
#include "step/weibull_strength.hpp"

using namespace breccia;

namespace {

// F(f) = 1 - 2^-((f/median)^m): the law's CDF, median `median`.
double weibull_cdf(double f, double m, double median) {
  return 1.0 - std::exp(-std::log(2.0) * std::pow(f / median, m));
}

// The Kolmogorov-Smirnov statistic D = sup |F_n - F| of a sample against the
// Weibull CDF of modulus m and median 1.
double ks_statistic(std::vector<double> x, double m) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = weibull_cdf(x[i], m, 1.0);
    d = std::max({d, (static_cast<double>(i) + 1.0) / n - f, f - static_cast<double>(i) / n});
  }
  return d;
}

// The asymptotic 1 % critical value of D: sqrt(ln(2 / 0.01) / 2) / sqrt(n)
// = 1.628 / sqrt(n) (Kolmogorov's distribution; n in the thousands here).
double ks_critical_1pct(std::size_t n) { return 1.628 / std::sqrt(static_cast<double>(n)); }

double median_of(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

// Series B of the paper with the law on: grains of one size d (m) unless
// d_max is given, 8 cells each (about 13 bonds a grain).
BiaxialSpec law_spec(double m, int count, double d, double d_max = 0.0) {
  BiaxialSpec s = paper_spec('B', 1e6);
  s.generation.count = count;
  s.generation.d_min = d;
  s.generation.d_max = d_max > 0.0 ? d_max : d;
  s.breakage.k_min = s.breakage.k_max = 8;
  s.breakage.weibull = {m, 0.3, -1.0};
  return s;
}

// Each bond's factor over its grain's median: Weibull of median 1 if the law holds.
std::vector<double> normalised_factors(const World& w, const WeibullStrength& law) {
  const std::vector<double> f = strength_factors(w), d = base_diameters(w);
  std::vector<double> out(f.size());
  for (std::size_t b = 0; b < f.size(); ++b)
    out[b] = f[b] / weibull_median(law, d[static_cast<std::size_t>(w.bonds.base[b])]);
  return out;
}

}  // namespace

TEST_CASE("the factors follow the Weibull CDF: Kolmogorov-Smirnov at the 1 % level") {
  // The drawing function itself, 20000 bonds per modulus.
  // (D depends on the uniform variates only, F(f(v)) = 1 - v: each modulus
  // gets a stream of its own.)
  const std::size_t n = 20000;
  std::uint64_t seed = 7;
  for (const double m : {1.5, 3.0, 10.0}) {
    const std::uint64_t stream = weibull_stream(seed++);
    std::vector<double> f(n);
    for (std::size_t b = 0; b < n; ++b) f[b] = weibull_factor(stream, b, m, 1.0);
    const double d = ks_statistic(f, m);
    MESSAGE("m = " << m << ": D = " << d << ", 1 % critical value 1.628 / sqrt(" << n << ") = " << ks_critical_1pct(n));
    CHECK(d < ks_critical_1pct(n));
    // The test can fail: the same sample against a modulus 10 % off is refused.
    CHECK(ks_statistic(f, 1.1 * m) > ks_critical_1pct(n));
    // And the factor is the inverse CDF of its uniform variate, by hand.
    const double v = weibull_uniform(stream, 5);
    CHECK(v > 0.0);
    CHECK(v < 1.0);
    CHECK(f[5] == doctest::Approx(std::pow(-std::log2(v), 1.0 / m)).epsilon(1e-14));
  }
  // Through a built assembly: every bond's strengths times its factor (one
  // entry each), the factors over their grain's median Weibull of median 1;
  // grains of sizes 0.2 to 0.4 m, so this holds the size scaling as well.
  const BiaxialSpec s = law_spec(4.0, 250, 0.2, 0.4);
  const World w = build_assembly(s);
  REQUIRE(per_bond_strengths(w));
  CHECK(w.bond_strengths.size() == w.bonds.size() + 1);  // the series' entry, then one per bond
  const BondStrength& nominal = w.bond_strengths[0];
  for (std::size_t b = 0; b < w.bonds.size(); ++b) {
    const BondStrength& own = w.bond_strengths[static_cast<std::size_t>(w.bonds.strength[b])];
    const double f = own.sigma_t / nominal.sigma_t;
    CHECK(own.sigma_c == doctest::Approx(f * nominal.sigma_c).epsilon(1e-15));
    CHECK(own.cohesion == doctest::Approx(f * nominal.cohesion).epsilon(1e-15));
    CHECK(own.mu_b == nominal.mu_b);
  }
  const std::vector<double> g = normalised_factors(w, s.breakage.weibull);
  const double d = ks_statistic(g, 4.0);
  MESSAGE("assembly of " << w.bonds.size() << " bonds, m = 4: D = " << d << ", critical "
                          << ks_critical_1pct(g.size()));
  CHECK(d < ks_critical_1pct(g.size()));
}

TEST_CASE("the median scales as (d1/d2)^-k: k = 2/m by default, or as given") {
  // Two assemblies of one grain size each, d1 = 0.2 m and d2 = 0.4 m, m = 5
  // (k = 0.4: the smaller grains' median is (d1/d2)^-k = 2^0.4 = 1.32 times
  // the larger's). Tolerance from the sample size: the sample median of n
  // draws has standard error 1 / (2 sqrt(n) g(M)), g(M) = m ln2 / (2 M) the
  // density at the median M, so ln(median) has s.e. 1.443 / (m sqrt(n)) and
  // the log of the ratio of two medians sqrt(2) times that; 4 standard errors
  // allowed (0.028 for m = 5, n ~ 3300 bonds: k = 0.4 is told from 0, or from
  // 3/m, by 10 s.e.).
  const double m = 5.0, d1 = 0.2, d2 = 0.4;
  for (const double k : {-1.0, 1.0}) {
    BiaxialSpec s1 = law_spec(m, 250, d1), s2 = law_spec(m, 250, d2);
    s1.breakage.weibull.size_exponent = s2.breakage.weibull.size_exponent = k;
    s2.generation.seed = 2;  // independent draws
    const World w1 = build_assembly(s1), w2 = build_assembly(s2);
    const std::vector<double> f1 = strength_factors(w1), f2 = strength_factors(w2);
    const double kk = s1.breakage.weibull.exponent();
    CHECK(kk == (k < 0.0 ? 2.0 / m : k));
    const double n = static_cast<double>(std::min(f1.size(), f2.size()));
    const double se = std::sqrt(2.0) * 1.4427 / (m * std::sqrt(n));
    const double measured = std::log(median_of(f1) / median_of(f2)), expected = -kk * std::log(d1 / d2);
    MESSAGE("k = " << kk << ": ln(median ratio) " << measured << ", expected " << expected << " +- " << 4.0 * se
                   << " (" << f1.size() << " and " << f2.size() << " bonds)");
    CHECK(std::fabs(measured - expected) <= 4.0 * se);
    // The median itself, by formula: 1 at d0, (d/d0)^-k elsewhere.
    CHECK(weibull_median(s1.breakage.weibull, 0.3) == 1.0);
    CHECK(weibull_median(s1.breakage.weibull, d1) == doctest::Approx(std::pow(d1 / 0.3, -kk)).epsilon(1e-15));
  }
}

namespace {

// A compaction with weak Weibull bonds: bonds break within the first steps.
// 130 grains of 8 cells: above the parallel thresholds of bodies and bonds.
BiaxialSpec breaking_spec() {
  BiaxialSpec s = law_spec(3.0, 130, 0.2, 0.4);
  apply_strength_scale(s, 2000.0);
  s.compaction.sigma3 = 2e6;
  s.dt_critical_fraction = 0.5;  // 8 cells: the paper's dt is above the critical step
  s.step.gravity = {0.0, -1e4};  // grains thrown onto each other at once
  return s;
}

std::string run_hash(BiaxialSpec s, int threads, SimdLevel simd, int steps, std::size_t* breaks = nullptr) {
  s.step.threads = threads;
  s.step.simd = simd;
  BiaxialTest t(s);
  for (int n = 0; n < steps; ++n) t.step();
  if (breaks) *breaks = t.world().breaks.size();
  return hash_hex(state_hash(t.world()));
}

bool same_strengths(const World& a, const World& b) {
  if (a.bond_strengths.size() != b.bond_strengths.size() || a.bonds.strength != b.bonds.strength) return false;
  return std::memcmp(a.bond_strengths.data(), b.bond_strengths.data(),
                     a.bond_strengths.size() * sizeof(BondStrength)) == 0;
}

}  // namespace

TEST_CASE("the law's runs are the same bits on every thread count and SIMD level, and through a checkpoint") {
  const BiaxialSpec s = breaking_spec();
  std::size_t breaks = 0;
  const int steps = 400;
  const std::string ref = run_hash(s, 1, SimdLevel::scalar, steps, &breaks);
  {
    const World w = build_assembly(s);
    REQUIRE(static_cast<std::int64_t>(w.bodies.size()) >= kParallelItems);
    REQUIRE(static_cast<std::int64_t>(w.bonds.size()) >= kParallelItems);
  }
  MESSAGE(breaks << " bonds broke in " << steps << " steps");
  REQUIRE(breaks > 0);  // the per-bond strengths decided something
  for (const SimdLevel l : test::simd_levels())
    for (const int t : {1, 2, 3})
      if (l == SimdLevel::scalar ? t > 1 : t != 2)  // scalar on 2 and 3 threads, wider levels on 1 and 3
        CHECK_MESSAGE(run_hash(s, t, l, steps) == ref, t << " threads, " << simd_name(l));
  // Without the law the same run differs: the factors are in the hash.
  BiaxialSpec off = s;
  off.breakage.weibull = {};
  CHECK(run_hash(off, 1, SimdLevel::scalar, steps) != ref);

  // A checkpoint half way, decoded into a fresh world and resumed: the
  // strengths bit for bit, the same hash, the same end.
  BiaxialTest a(s);
  for (int n = 0; n < steps / 2; ++n) a.step();
  REQUIRE(!a.world().breaks.empty());
  const std::size_t breaks_half = a.world().breaks.size();
  const std::vector<std::uint8_t> bytes = encode_checkpoint(a.world(), encode_protocol({a.spec(), a.state(), true}));
  LoadedCheckpoint c = decode_checkpoint(bytes);
  CHECK(same_strengths(c.world, a.world()));
  CHECK(state_hash(c.world) == state_hash(a.world()));
  const ProtocolImage p = decode_protocol(c.protocol_blob);
  CHECK(p.spec.breakage.weibull.modulus == 3.0);  // version 3 of the blob holds the law
  CHECK(p.spec.breakage.weibull.reference_diameter == 0.3);
  BiaxialTest b(p.spec, std::move(c.world), p.state);
  for (int n = 0; n < steps / 2; ++n) {
    a.step();
    b.step();
  }
  CHECK(b.world().breaks.size() > breaks_half);  // bonds broke after the restart too
  CHECK(same_strengths(a.world(), b.world()));
  CHECK(hash_hex(state_hash(b.world())) == ref);
  CHECK(hash_hex(state_hash(a.world())) == ref);
}

TEST_CASE("the law off: worlds, protocol blobs and hashes as they were before it existed") {
  // Hashes of the state and of the protocol blob written by the build before
  // the law (40 grains of the paper's series B and A), unchanged.
  struct Case {
    char series;
    int steps;
    const char* state;
    std::uint64_t blob;
  };
  for (const Case& k : {Case{'B', 0, "98d39f7168ede538", 0x1a059bacd0afe8d1ull},
                        Case{'B', 300, "48865532a7d9abaa", 0x5977dbe412797be8ull},
                        Case{'A', 300, "b75e84193df2140f", 0xf228223571026fc7ull}}) {
    BiaxialSpec s = paper_spec(k.series, 1e6);
    s.generation.count = 40;
    s.step.simd = SimdLevel::scalar;
    BiaxialTest t(s);
    for (int n = 0; n < k.steps; ++n) t.step();
    INFO("series " << k.series << ", step " << k.steps);
    CHECK(hash_hex(state_hash(t.world())) == k.state);
    const std::string blob = encode_protocol({t.spec(), t.state(), true});
    CHECK(xxh3({reinterpret_cast<const std::uint8_t*>(blob.data()), blob.size()}) == k.blob);
    CHECK(t.world().bond_strengths.size() == 1);  // one shared entry, as ever
    CHECK_FALSE(per_bond_strengths(t.world()));
  }
}

TEST_CASE("bad law parameters and diameters are refused, naming them, with the world unchanged") {
  World w = build_assembly(law_spec(4.0, 5, 0.3));
  const World before = w;
  const std::vector<double> d = base_diameters(w);
  auto error = [&](WeibullStrength law, std::vector<double> dd) -> std::string {
    try {
      apply_weibull_strengths(w, dd, law, 1);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return {};
  };
  CHECK(error({-1.0, 0.3, -1.0}, d).find("weibull_modulus = -1") != std::string::npos);
  CHECK(error({0.2, 0.3, -1.0}, d).find("weibull_modulus") != std::string::npos);
  CHECK(error({4.0, 0.0, -1.0}, d).find("weibull_reference_diameter_m = 0") != std::string::npos);
  CHECK(error({4.0, 0.3, 11.0}, d).find("size_exponent = 11") != std::string::npos);
  std::vector<double> bad = d;
  bad[static_cast<std::size_t>(w.bonds.base[0])] = 0.0;
  CHECK(error({4.0, 0.3, -1.0}, bad).find("diameter of base particle") != std::string::npos);
  CHECK(error({4.0, 0.3, -1.0}, {}).find("diameter of base particle") != std::string::npos);
  CHECK(same_strengths(w, before));
  CHECK(state_hash(w) == state_hash(before));
  // validate_spec names the key too, and the law needs bonds.
  BiaxialSpec s = law_spec(0.0, 5, 0.3);
  s.breakage.weibull.modulus = -2.0;
  CHECK_THROWS_WITH_AS(build_assembly(s), doctest::Contains("breakage.weibull_modulus"), std::invalid_argument);
  BiaxialSpec a = paper_spec('A', 1e6);
  a.breakage.weibull = {4.0, 0.3, -1.0};
  CHECK_THROWS_WITH_AS(validate_spec(a), doctest::Contains("needs breakage"), std::invalid_argument);
}
