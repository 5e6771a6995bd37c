// The values a test reports at its end are its end state's: summary.json
// against the end row of curves.csv (the peak may be the end row, and says
// so), a compaction-only run's nulls, and `unbalanced` measured at every row
// without changing a bit of the state.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/campaign.hpp"
#include "app/scenario.hpp"
#include "app/table3.hpp"
#include "app/test_tracker.hpp"
#include "format/state_hash.hpp"
#include "measure/balance.hpp"
#include "test_dir.hpp"

using namespace breccia;

namespace {

// A 30-grain breakage test whose mobilised friction still rises at its end
// (2 % strain), and whose soft contacts overlap by a third of a grain.
constexpr const char* kScenario = R"(name = "end_values"
[campaign]
series = ["B"]
sigma3_mpa = [2.0]
[generation]
count = 30
[compaction]
min_steps = 500
max_steps = 8000
tolerance = 0.03
balance = 0.05
friction = 0.0
[shear]
strain_rate = 0.05
final_strain = 0.02
[series.B]
sigma_t_mpa = 3.5
cohesion_mpa = 7.5
)";

BiaxialSpec test_spec(const std::string& text) {
  return parse_scenario(text, "end_values.toml").test_spec('B', 2.0);
}

struct Curves {
  std::vector<std::string> head;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& col) const {
    const auto k = std::find(head.begin(), head.end(), col);
    REQUIRE(k != head.end());
    return rows.at(row).at(static_cast<std::size_t>(k - head.begin()));
  }
};

Curves read_curves(const std::string& path) {
  std::ifstream f(path);
  Curves c;
  std::string line;
  std::getline(f, line);
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) c.head.push_back(cell);
  while (std::getline(f, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    c.rows.push_back(row);
  }
  return c;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

double deg(double s) { return std::asin(s) * 180.0 / std::numbers::pi; }

}  // namespace

TEST_CASE("the end-of-test values are the end row's; a peak at the end is flagged as a lower bound") {
  const std::string dir = fresh_test_dir("end_values", "shear");
  const TestResult r = run_test(test_spec(kScenario), true, dir, 1, 0, {});
  REQUIRE(r.error.empty());
  const Curves c = read_curves(dir + "/curves.csv");
  const nlohmann::json j = read_json(dir + "/summary.json");
  const std::size_t end = c.rows.size() - 1;
  CHECK(c.at(end, "stage") == 2);
  // (curves.csv holds 9 digits, z 6)
  CHECK(j.at("volumetric_strain_final").get<double>() == doctest::Approx(c.at(end, "volumetric_strain")).epsilon(1e-8));
  CHECK(j.at("z_final").get<double>() == doctest::Approx(c.at(end, "z")).epsilon(1e-5));
  CHECK(j.at("max_overlap_rel").get<double>() == doctest::Approx(c.at(end, "max_overlap_rel")).epsilon(1e-5));
  // The peak over the rows of shearing, the end row included; the residual
  // over the last 10 % of the strain, the end row included.
  std::size_t peak = 0;
  double best = -1.0, residual = 0.0;
  int n_residual = 0;
  for (std::size_t k = 0; k <= end; ++k) {
    if (c.at(k, "stage") < 1) continue;
    const double s = c.at(k, "sin_phi_boundary");
    if (c.at(k, "syy_boundary_pa") > c.at(k, "sxx_boundary_pa") && s > best) {
      best = s;
      peak = k;
    }
    if (c.at(k, "axial_strain") >= 0.9 * 0.02) {
      residual += s;
      ++n_residual;
    }
  }
  REQUIRE(best > 0.0);
  CHECK(peak == end);  // this sample is still rising when shearing stops
  CHECK(j.at("phi_peak_deg").get<double>() == doctest::Approx(deg(best)).epsilon(1e-7));
  CHECK(j.at("axial_strain_at_peak").get<double>() == doctest::Approx(c.at(peak, "axial_strain")).epsilon(1e-8));
  CHECK(j.at("phi_residual_deg").get<double>() == doctest::Approx(deg(residual / n_residual)).epsilon(1e-7));
  REQUIRE(j.contains("peak_reached"));
  CHECK(j.at("peak_reached") == false);
  CHECK(std::string(peak_remark(r)).find("lower bound") != std::string::npos);
  // The overlaps of a third of a grain are warned about.
  CHECK(r.warning.find("max_overlap_rel") != std::string::npos);
  CHECK(j.at("warning").get<std::string>() == r.warning);
  // Table 3 says so too: the CSV column, the Markdown mark and its footnote.
  write_table3({r}, dir);
  const std::string csv = slurp(dir + "/table3.csv"), md = slurp(dir + "/table3.md");
  CHECK(csv.find(",axial_strain_at_peak,peak_reached,") != std::string::npos);
  CHECK(csv.find(",0.02000,0,") != std::string::npos);
  CHECK(md.find("| >= ") != std::string::npos);
  CHECK(md.find("1 (1 still rising)") != std::string::npos);
  CHECK(md.find("lower bound") != std::string::npos);
  // The pooled comparison reads the column back.
  write_table3_comparison(dir, {dir}, dir);
  const std::string cmp = slurp(dir + "/table3_comparison.md");
  CHECK(cmp.find("| >= 5.0 | >= 5.0 +- 0.0 | 1 (1 still rising) |") != std::string::npos);
  REQUIRE(read_table3(dir).size() == 1);
  CHECK(read_table3(dir)[0].peak_reached == 0);
}

TEST_CASE("unbalanced is measured at every row, by the compaction criterion's definition") {
  const std::string dir = fresh_test_dir("end_values", "unbalanced");
  REQUIRE(run_test(test_spec(kScenario), true, dir, 1, 0, {}).error.empty());
  const Curves c = read_curves(dir + "/curves.csv");
  std::set<double> shear;
  int n = 0;
  for (std::size_t k = 0; k < c.rows.size(); ++k)
    if (c.at(k, "stage") >= 1) {
      shear.insert(c.at(k, "unbalanced"));
      ++n;
    }
  REQUIRE(n > 10);
  CHECK(shear.size() >= static_cast<std::size_t>(n - 2));  // one value per row, not the compaction's last
  // Where compaction checks its criterion, the row's value is the criterion's.
  BiaxialTest t(test_spec(kScenario));
  while (t.state().stage == Stage::compaction && t.state().stage_steps < 600) t.step();
  REQUIRE(t.state().stage_steps == 600);
  CHECK(t.sample().unbalanced == t.state().unbalanced);
  CHECK(t.sample().unbalanced == unbalanced_ratio(t.world()));
}

TEST_CASE("measuring at every step changes no bit of the state") {
  BiaxialTest a(test_spec(kScenario)), b(test_spec(kScenario));
  for (int k = 0; k < 1500; ++k) {
    (void)a.sample();
    a.step();
    b.step();
  }
  CHECK(a.world().step == 1500);
  CHECK(state_hash(a.world()) == state_hash(b.world()));
  CHECK(a.state().unbalanced == b.state().unbalanced);
}

TEST_CASE("a compaction-only run: the end row is stage 2, values of shearing are null, the others real") {
  std::string text = kScenario;
  text.replace(text.find("[campaign]\n"), 11, "[campaign]\nstages = [\"compaction\"]\n");
  const std::string dir = fresh_test_dir("end_values", "compaction");
  const TestResult r = run_test(test_spec(text), false, dir, 1, 0, {});
  REQUIRE(r.error.empty());
  const Curves c = read_curves(dir + "/curves.csv");
  const nlohmann::json j = read_json(dir + "/summary.json");
  const std::size_t end = c.rows.size() - 1;
  CHECK(c.at(end, "stage") == 2);
  for (const char* k : {"phi_peak_deg", "axial_strain_at_peak", "phi_residual_deg", "peak_reached",
                        "volumetric_strain_final", "max_dilation", "bonds_broken_pct_at_third_of_strain"}) {
    INFO(k);
    CHECK(j.at(k).is_null());
  }
  for (const char* k : {"max", "mean", "at_peak"}) CHECK(j.at("lateral_stress_error").at(k).is_null());
  REQUIRE(j.at("z_final").is_number());
  CHECK(c.at(end, "z") > 3.0);
  CHECK(j.at("z_final").get<double>() == doctest::Approx(c.at(end, "z")).epsilon(1e-5));
  CHECK(j.at("z_initial").get<double>() == j.at("z_final").get<double>());
  CHECK(j.at("calibration").at("damping_stress_over_sigma3").get<double>() > 0.0);
  CHECK(j.at("max_overlap_rel").get<double>() == doctest::Approx(c.at(end, "max_overlap_rel")).epsilon(1e-5));
  CHECK(peak_text(r) == "no friction angle (no shearing, or no compression peak)");
}

TEST_CASE("the tracker keeps the largest overlap; a tracker of an earlier build still loads") {
  const std::string dir = fresh_test_dir("end_values", "tracker");
  TestTracker t;
  t.step = 7;
  t.max_overlap_rel = 0.125;
  save_tracker(dir + "/t.json", t);
  CHECK(load_tracker(dir + "/t.json").max_overlap_rel == 0.125);
  nlohmann::json j = read_json(dir + "/t.json");
  j.erase("max_overlap_rel");
  std::ofstream(dir + "/old.json") << j.dump();
  CHECK(load_tracker(dir + "/old.json").max_overlap_rel == 0.0);
}
