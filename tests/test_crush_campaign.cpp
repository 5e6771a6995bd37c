// A crush campaign (test = "crush"): its scenario keys and their refusals, its
// plan of one unit per grain with seeds by (seed, size, grain), a small
// campaign's files, and a grain stopped and run again going on from its
// checkpoint to the uninterrupted run's hash.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "app/crush_merge.hpp"
#include "app/crush_plan.hpp"
#include "app/crush_run.hpp"
#include "app/test_unit.hpp"
#include "test_dir.hpp"

using namespace breccia;
namespace fs = std::filesystem;

namespace {

const char* kTiny = R"(name = "tiny-crush"
test = "crush"
[crush]
diameters_m = [0.05, 0.1]
grains = 3
[material]
kn = 2.0e8
ks = 2.0e8
[series.B]
subparticles = [6, 6]
lambda = 1.0
sigma_t_mpa = 3.5
sigma_c_mpa = 35.0
cohesion_mpa = 7.5
)";

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "x.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("examples/crushing.toml: three sizes of 50 grains, one plan unit each, seeds by size and grain") {
  const Scenario sc = load_scenario(std::string(BRECCIA_SOURCE_DIR) + "/examples/crushing.toml");
  REQUIRE(sc.test == TestKind::crush);
  CHECK(sc.crush.diameters == std::vector<double>{0.1, 0.2, 0.4});
  CHECK(sc.crush.grains == 50);
  const Plan p = make_plan(sc);
  REQUIRE(p.tests.size() == 150);
  CHECK(p.tests.front().name == "B_d0.1m_g01");
  CHECK(p.tests.back().name == "B_d0.4m_g50");
  // Each grain's own seed is a pure function of (generation.seed, size, grain).
  std::set<std::uint64_t> seeds;
  for (const auto& t : p.tests) {
    CHECK(t.is_crush);
    CHECK(t.seed == 1);
    seeds.insert(crush_seed(t.seed, t.crush.size_index, t.crush.grain_index));
  }
  CHECK(seeds.size() == 150);
  CHECK(p.tests[57].crush.size_index == 1);
  CHECK(p.tests[57].crush.grain_index == 7);
  CHECK(quick_scenario(sc).crush.grains == 8);
  CHECK(make_plan(quick_scenario(sc)).tests.size() == 24);
  // The settings are in the scenario hash; the number of grains is not.
  Scenario other = sc;
  other.crush.settings.force_drop = 0.4;
  CHECK(scenario_hash(other) != scenario_hash(sc));
  other = sc;
  other.crush.grains = 10;
  CHECK(scenario_hash(other) == scenario_hash(sc));
}

TEST_CASE("a crush's spec file whose grain is not its blob's is refused, naming the field") {
  const Scenario sc = parse_scenario(kTiny, "tiny.toml");
  const std::string dir = fresh_test_dir("crush", "spec_edit");
  write_plan(make_plan(sc), dir);
  const std::string spec = dir + "/specs/B_d0.1m_g2.json";
  const PlannedTest t = read_test_spec(spec);
  CHECK(t.is_crush);
  CHECK(t.crush.diameter == 0.1);
  CHECK(t.crush.grain_index == 1);
  std::ifstream in(spec);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto at = text.find("\"size_index\": 1");
  REQUIRE(at != std::string::npos);
  text.replace(at, 15, "\"size_index\": 0");
  std::ofstream(spec) << text;
  CHECK_THROWS_WITH_AS(read_test_spec(spec), doctest::Contains("size_index"), std::runtime_error);
}

TEST_CASE("a crush campaign's bad keys are refused, naming the key") {
  const std::string t = kTiny;
  CHECK(error_of(t + "breakage = false\n").find("series.B.breakage") != std::string::npos);
  CHECK(error_of(t + "breakage = false\n").find("needs breakage") != std::string::npos);
  CHECK(error_of(std::string(kTiny).replace(std::string(kTiny).find("[6, 6]"), 6, "[1, 1]"))
            .find("series.B.subparticles") != std::string::npos);
  CHECK(error_of(t + "dt = 1e-5\n").find("series.B.dt") != std::string::npos);
  const std::string head = "test = \"crush\"\n";
  CHECK(error_of(head + "[crush]\nseries = \"B-inf\"\n").find("crush.series") != std::string::npos);
  CHECK(error_of(head + "[crush]\nseries = \"A\"\n").find("no breakage") != std::string::npos);
  CHECK(error_of(head + "[crush]\ndiameters_m = [0.2, 0.1]\n").find("crush.diameters_m must increase") !=
        std::string::npos);
  CHECK(error_of(head + "[crush]\ndiameters_m = [0.0]\n").find("crush.diameters_m") != std::string::npos);
  CHECK(error_of(head + "[crush]\nforce_drop = 1.5\n").find("crush.force_drop") != std::string::npos);
  CHECK(error_of(head + "[campaign]\nsigma3_mpa = [1.0]\n").find("campaign.sigma3_mpa") != std::string::npos);
  CHECK(error_of(head + "[shear]\nfinal_strain = 0.1\n").find("shear") != std::string::npos);
  CHECK(error_of("[crush]\ngrains = 3\n").find("crush applies only to test = \"crush\"") != std::string::npos);
  CHECK(error_of(head + "[crush]\ngrain = 3\n").find("unknown key 'crush.grain'") != std::string::npos);
}

TEST_CASE("a small crush campaign writes its tables, and a stopped grain goes on to the same bits") {
  const Scenario sc = parse_scenario(kTiny, "tiny.toml");
  const std::string out = fresh_test_dir("crush", "campaign");
  CampaignOptions opt;
  opt.out_dir = out;
  opt.jobs = 1;
  const auto res = run_campaign(sc, opt);
  REQUIRE(res.size() == 6);
  for (const auto& r : res) {
    INFO(r.name << ": " << r.error);
    CHECK(r.error.empty());
    CHECK(r.crush);
    CHECK(r.peak_force > 0.0);
    CHECK(fs::exists(out + "/" + r.name + "/curve.csv"));
    CHECK(fs::exists(out + "/" + r.name + "/final.brc"));
  }
  for (const char* f : {"crush.csv", "crush_sizes.csv", "crush_fit.json", "crush.md", "manifest.json", "plan.json"})
    CHECK(fs::exists(out + "/" + std::string(f)));
  std::ifstream fj(out + "/crush_fit.json");
  const auto fit = nlohmann::json::parse(fj);
  CHECK(fit.at("sizes").size() == 2);
  CHECK(fit.at("size_effect").at("sizes").get<int>() == 2);
  // One grain again as a plan unit, stopped part-way: it goes on from its
  // checkpoint, on 2 threads, to the campaign's hash and files.
  const Plan plan = read_plan(out);
  const PlannedTest& t = plan.tests[4];
  const std::string dir = fresh_test_dir("crush", "unit");
  TestControl stop;
  stop.stop_at_step = res[4].steps / 2;
  const TestResult a = run_planned_test(t, dir, 1, -1, {}, {}, kRecordCheckpointEvery, stop);
  REQUIRE(!a.paused_at.empty());
  CHECK(!fs::exists(dir + "/summary.json"));
  // (run_planned_test would go on from there by itself, and run from step 0
  // if that failed: resumed here by hand, so that a failure shows.)
  TestControl resume;
  resume.resume_from = dir + "/checkpoint.brc";
  const TestResult b = run_crush_test(t.crush, dir, 2, -1, {}, {}, kRecordCheckpointEvery, resume);
  CHECK(b.error.empty());
  CHECK(b.state_hash == res[4].state_hash);
  CHECK(unit_status(t, dir).state == UnitState::complete);
  auto text = [](const std::string& path) {
    std::ifstream f(path);
    return std::string((std::istreambuf_iterator<char>(f)), {});
  };
  CHECK(text(dir + "/curve.csv") == text(out + "/" + t.name + "/curve.csv"));
  CHECK(text(dir + "/breaks.csv") == text(out + "/" + t.name + "/breaks.csv"));
  // The merge of the campaign's folder gives the same table again.
  std::ifstream c1(out + "/crush.csv");
  const std::string before((std::istreambuf_iterator<char>(c1)), {});
  merge_campaign(out);
  std::ifstream c2(out + "/crush.csv");
  CHECK(std::string((std::istreambuf_iterator<char>(c2)), {}) == before);
}

TEST_CASE("the summary ranks each size's grains, fits them and gives the size effect beside the law's -k") {
  std::vector<CrushRow> rows;
  // Two sizes whose strengths are the same numbers scaled by d^-0.4.
  const double sig[] = {3e6, 5e6, 4e6, 6e6, 7e6};
  for (int size = 0; size < 2; ++size)
    for (int k = 0; k < 5; ++k) {
      CrushRow r;
      char name[16];
      std::snprintf(name, sizeof name, "g%d%d", size, k);
      r.name = name;
      r.size_index = size;
      r.diameter = size ? 0.2 : 0.1;
      r.sigma = sig[k] * std::pow(r.diameter / 0.1, -0.4);
      r.law_exponent = 0.4;
      rows.push_back(r);
    }
  CrushSummary s = summarise_crush(rows);
  REQUIRE(s.sizes.size() == 2);
  CHECK(s.rows[0].sigma == 3e6);
  CHECK(s.rows[0].survival == doctest::Approx(0.9));
  CHECK(s.rows[4].survival == doctest::Approx(0.1));
  CHECK(s.sizes[0].fit.m == doctest::Approx(s.sizes[1].fit.m));
  CHECK(s.size_effect.slope == doctest::Approx(-0.4));
  CHECK(s.law_exponent == doctest::Approx(0.4));
  rows[3].law_exponent = -1.0;  // one grain without the law: no one k
  CHECK(summarise_crush(rows).law_exponent < 0.0);
}
