// The --quick campaign end to end: what must hold even when it is small
// (the checks; docs/validation.md has the full campaign).
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/campaign.hpp"
#include "app/table3.hpp"

using namespace breccia;

namespace {

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(f, line);) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

int column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return static_cast<int>(k);
  FAIL("no column " << name);
  return -1;
}

}  // namespace

TEST_CASE("quick campaign: compaction reaches sigma3, B breaks bonds, A does not, table3 has 8 rows") {
  const Scenario sc = quick_scenario(paper_literal_scenario());
  CampaignOptions opt;
  opt.out_dir = std::string(BRECCIA_BINARY_DIR) + "/test-quick-campaign";
  opt.jobs = 2;
  const auto results = run_campaign(sc, opt);
  REQUIRE(results.size() == 8);
  for (const auto& r : results) {
    INFO("test " << std::string(1, r.series) << " " << r.sigma3_mpa << " MPa");
    REQUIRE(r.error.empty());
    CHECK(r.compaction_converged);
    const auto rows = read_csv(r.dir + "/curves.csv");
    REQUIRE(rows.size() > 3);
    const auto& h = rows[0];
    const int stage = column(h, "stage"), sxx = column(h, "sxx_boundary_pa"), syy = column(h, "syy_boundary_pa");
    const int vol = column(h, "volumetric_strain");
    // The first shear sample is taken the step compaction converged: the
    // walls hold sigma3 within the quick scenario's tolerance (3 %), plus 1 %
    // for the one step of servo motion since the check.
    std::size_t last = 0;
    for (std::size_t k = rows.size() - 1; k >= 1; --k)
      if (rows[k][stage] == "1") last = k;
    REQUIRE(last > 0);
    const double s3 = r.sigma3_mpa * 1e6;
    CHECK(std::stod(rows[last][sxx]) == doctest::Approx(s3).epsilon(0.04));
    CHECK(std::stod(rows[last][syy]) == doctest::Approx(s3).epsilon(0.04));
    for (std::size_t k = 1; k < rows.size(); ++k) CHECK(std::isfinite(std::stod(rows[k][vol])));
    CHECK(std::isfinite(r.phi_peak_deg));
    CHECK(r.phi_peak_deg > 0.0);
    CHECK(r.state_hash.size() == 16);
    if (r.series == 'A') CHECK(r.breaks == 0);
    // summary.json is JSON (NaN written as null) and says which test it is.
    std::ifstream sj(r.dir + "/summary.json");
    const nlohmann::json j = nlohmann::json::parse(sj);
    CHECK(j.at("series").get<std::string>() == std::string(series_name(r.series)));
    CHECK(j.at("sigma3_mpa").get<double>() == r.sigma3_mpa);
    CHECK(j.at("state_hash").get<std::string>() == r.state_hash);
    CHECK(j.at("paper_phi_deg").get<double>() == paper_phi_deg(r.series, r.sigma3_mpa));
    CHECK(j.at("calibration").at("contact_stiffness_scale").get<double>() == 1.0);
  }
  int b_breaks = 0;
  for (const auto& r : results)
    if (r.series == 'B') b_breaks += r.breaks;
  CHECK(b_breaks > 0);
  const auto table = read_csv(opt.out_dir + "/table3.csv");
  CHECK(table.size() == 9);  // header + 8 tests
  CHECK(table[0][0] == "series");
  std::ifstream md(opt.out_dir + "/table3.md");
  CHECK(md.good());
}

TEST_CASE("the embedded campaigns are examples/paper.toml and paper_literal.toml, byte for byte") {
  for (const auto& [file, text] : {std::pair{"paper.toml", paper_scenario_toml()},
                                   std::pair{"paper_literal.toml", paper_literal_scenario_toml()}}) {
    std::ifstream f(std::string(BRECCIA_SOURCE_DIR) + "/examples/" + file, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    CHECK(ss.str() == std::string(text));
  }
  const Scenario sc = paper_literal_scenario();
  CHECK(sc.series.size() == 2);
  CHECK(sc.sigma3_mpa.size() == 4);
  CHECK(sc.series_a.step.dt == 3.2e-4);
  CHECK(sc.series_b.step.dt == 1.52e-4);
  CHECK(sc.series_b.breakage.enabled);
  CHECK_FALSE(sc.series_a.breakage.enabled);
  CHECK(sc.series_b.breakage.strength.sigma_t == 35e6);
}

TEST_CASE("the calibrated campaign derives dt and damping from s_k, and B-inf never breaks") {
  const Scenario lit = paper_literal_scenario();
  const Scenario sc = paper_scenario();
  const double sk = sc.stiffness_scale;
  REQUIRE(sk > 1.0);
  const double r = std::sqrt(sk);
  for (const char se : {'A', 'B', 'I'}) {
    const BiaxialSpec& c = sc.series_spec(se);
    const BiaxialSpec& l = lit.series_spec(se == 'I' ? 'B' : se);
    INFO("series " << series_name(se));
    // Derived, never fitted: kn, ks x s_k; dt / sqrt(s_k); c x sqrt(s_k), so
    // that c dt (the damping per step) is the paper's. Relative 1e-15: one
    // multiplication and one division of doubles.
    CHECK(c.material.kn == doctest::Approx(l.material.kn * sk).epsilon(1e-15));
    CHECK(c.material.ks == doctest::Approx(l.material.ks * sk).epsilon(1e-15));
    CHECK(c.step.dt == doctest::Approx(l.step.dt / r).epsilon(1e-15));
    CHECK(c.step.damp_t * c.step.dt == doctest::Approx(l.step.damp_t * l.step.dt).epsilon(1e-14));
    CHECK(c.step.damp_r * c.step.dt == doctest::Approx(l.step.damp_r * l.step.dt).epsilon(1e-14));
    CHECK(c.stiffness_scale == sk);
  }
  const auto& b = sc.series_b.breakage;
  const auto& lb = lit.series_b.breakage;
  CHECK(b.strength.sigma_t == doctest::Approx(lb.strength.sigma_t / b.strength_scale).epsilon(1e-15));
  CHECK(b.strength.sigma_c == doctest::Approx(lb.strength.sigma_c / b.strength_scale).epsilon(1e-15));
  CHECK(b.strength.cohesion == doctest::Approx(lb.strength.cohesion / b.strength_scale).epsilon(1e-15));
  CHECK(b.strength.mu_b == lb.strength.mu_b);
  CHECK(sc.series_binf.breakage.enabled);
  CHECK(sc.series_binf.breakage.unbreakable);
  CHECK(sc.series_binf.breakage.strength.sigma_t >= 1e30);
  // The literal campaign is untouched by the calibration keys.
  CHECK(lit.stiffness_scale == 1.0);
  CHECK(lit.series_a.boundary.servo_integral == 0.0);
}

TEST_CASE("seeds: independent samples, mean and sd in table3; B-inf never breaks") {
  Scenario sc = quick_scenario(paper_scenario());
  sc.series = {'A', 'I'};
  sc.sigma3_mpa = {1.0};
  sc.seeds = 2;
  CampaignOptions opt;
  opt.out_dir = std::string(BRECCIA_BINARY_DIR) + "/test-quick-seeds";
  opt.jobs = 2;
  const auto results = run_campaign(sc, opt);
  REQUIRE(results.size() == 4);
  for (const auto& r : results) {
    REQUIRE(r.error.empty());
    INFO(r.name);
    CHECK(r.seed == paper_scenario().series_a.generation.seed + static_cast<std::uint64_t>(r.seed_index));
    CHECK(r.name.find("_s" + std::to_string(r.seed_index + 1)) != std::string::npos);
    if (r.series == 'I') {
      CHECK(r.bonds > 0);
      CHECK(r.breaks == 0);
    }
  }
  // Two samples of one test are different assemblies.
  CHECK(results[0].state_hash != results[1].state_hash);
  const auto stats = seed_stats(results);
  REQUIRE(stats.size() == 2);
  for (const auto& s : stats) {
    CHECK(s.n == 2);
    const auto& a = s.series == 'A' ? results[0] : results[2];
    const auto& b = s.series == 'A' ? results[1] : results[3];
    CHECK(s.phi_mean == doctest::Approx(0.5 * (a.phi_peak_deg + b.phi_peak_deg)).epsilon(1e-12));
    // Sample sd of two values: |a - b| / sqrt(2).
    CHECK(s.phi_sd == doctest::Approx(std::fabs(a.phi_peak_deg - b.phi_peak_deg) / std::sqrt(2.0)).epsilon(1e-12));
  }
  std::ifstream md(opt.out_dir + "/table3.md");
  std::stringstream ss;
  ss << md.rdbuf();
  CHECK(ss.str().find("+-") != std::string::npos);
  CHECK(ss.str().find("B-inf") != std::string::npos);
  const auto table = read_csv(opt.out_dir + "/table3.csv");
  CHECK(table.size() == 5);  // header + 2 series x 2 samples
}
