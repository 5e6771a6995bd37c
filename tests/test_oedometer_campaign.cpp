// An oedometer campaign (test = "oedometer"): its scenario keys and their
// refusals, the stages they make, its plan of one unit per series and seed,
// a spec file whose sample is not its blob's, and the analysis of the stages.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "app/oedometer_plan.hpp"
#include "app/oedometer_run.hpp"
#include "format/oedometer_blob.hpp"
#include "test_dir.hpp"

using namespace breccia;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "x.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("examples/oedometer.toml: A and B, 0.25 to 64 MPa two stages per doubling, one plan unit each") {
  const Scenario sc = load_scenario(BRECCIA_SOURCE_DIR "/examples/oedometer.toml");
  REQUIRE(sc.test == TestKind::oedometer);
  REQUIRE(sc.oedometer.stresses.size() == 17);
  CHECK(sc.oedometer.stresses.front() == 0.25e6);
  CHECK(sc.oedometer.stresses.back() == 64e6);
  CHECK(oedometer_targets(sc.oedometer).size() == 33);
  const Plan p = make_plan(sc);
  REQUIRE(p.tests.size() == 2);
  CHECK(p.tests[0].name == "A_oedometer");
  CHECK(p.tests[1].name == "B_oedometer");
  CHECK(p.tests[0].is_oedometer);
  CHECK_FALSE(p.tests[0].oedometer.base.breakage.enabled);
  CHECK(p.tests[1].oedometer.base.breakage.enabled);
  CHECK(is_oedometer_blob(p.tests[1].blob));
  // --quick: one stage per doubling up to 16 x the first, fewer grains.
  const Scenario q = quick_scenario(sc);
  CHECK(q.oedometer.stresses == std::vector<double>{0.25e6, 0.5e6, 1e6, 2e6, 4e6});
  CHECK(q.series_b.generation.count == 40);
  CHECK(scenario_hash(q) != scenario_hash(sc));
  // Several samples: numbered units with their seeds.
  Scenario s3 = sc;
  s3.seeds = 2;
  const Plan p3 = make_plan(s3);
  REQUIRE(p3.tests.size() == 4);
  CHECK(p3.tests[1].name == "A_oedometer_s2");
  CHECK(p3.tests[1].seed == sc.series_a.generation.seed + 1);
  CHECK(p3.tests[1].oedometer.seed_index == 1);
}

TEST_CASE("an oedometer's spec file whose sample is not its blob's is refused, naming the field") {
  Scenario sc = load_scenario(BRECCIA_SOURCE_DIR "/examples/oedometer.toml");
  sc.seeds = 2;
  const std::string dir = fresh_test_dir("oedometer", "spec_edit");
  write_plan(make_plan(sc), dir);
  const std::string spec = dir + "/specs/B_oedometer_s2.json";
  const PlannedTest t = read_test_spec(spec);
  CHECK(t.is_oedometer);
  CHECK(t.oedometer.settings.stresses.size() == 17);
  std::ifstream in(spec);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto at = text.find("\"test\": \"oedometer\"");
  REQUIRE(at != std::string::npos);
  text.replace(at, 19, "\"test\": \"biaxial\"  ");
  std::ofstream(spec) << text;
  CHECK_THROWS_WITH_AS(read_test_spec(spec), doctest::Contains("test"), std::runtime_error);
}

TEST_CASE("an oedometer campaign's bad keys are refused, naming the key") {
  const std::string head = "test = \"oedometer\"\n";
  CHECK(error_of(head + "[oedometer]\nstresses_mpa = [1.0, 0.5]\n").find("oedometer.stresses_mpa must rise") !=
        std::string::npos);
  CHECK(error_of(head + "[oedometer]\nstresses_mpa = [-1.0, 0.5]\n").find("oedometer.stresses_mpa[0]") !=
        std::string::npos);
  CHECK(error_of(head + "[oedometer]\nstress_start_mpa = 4.0\nstress_end_mpa = 2.0\n")
            .find("oedometer.stress_end_mpa") != std::string::npos);
  CHECK(error_of(head + "[oedometer]\nstresses_mpa = [1.0, 2.0]\nstages_per_doubling = 3\n")
            .find("oedometer.stages_per_doubling") != std::string::npos);
  CHECK(error_of(head + "[oedometer]\ntolerance = 0.0\n").find("oedometer.tolerance") != std::string::npos);
  CHECK(error_of(head + "[oedometer]\nbalance = 2.0\n").find("oedometer.balance") != std::string::npos);
  CHECK(error_of(head + "[oedometer]\nmin_stage_steps = 10\nmax_stage_steps = 5\n")
            .find("oedometer.max_stage_steps") != std::string::npos);
  CHECK(error_of(head + "[oedometer]\nunload_to_mpa = 100.0\n").find("oedometer.unload_to_mpa") !=
        std::string::npos);
  CHECK(error_of(head + "[oedometer]\nstages = 3\n").find("unknown key 'oedometer.stages'") != std::string::npos);
  CHECK(error_of(head + "[simulation]\ngravity = [0.0, -9.81]\n").find("simulation.gravity") != std::string::npos);
  CHECK(error_of(head + "[boundary]\nkind = \"flexible\"\n").find("boundary.kind") != std::string::npos);
  CHECK(error_of(head + "[campaign]\nsigma3_mpa = [1.0]\n").find("campaign.sigma3_mpa") != std::string::npos);
  CHECK(error_of("[oedometer]\nsieves = 10\n").find("oedometer applies only to test = \"oedometer\"") !=
        std::string::npos);
  // Accepted: the list, and unloading to a stress on the way.
  CHECK(error_of(head + "[oedometer]\nstresses_mpa = [1.0, 2.0, 4.0]\nunload_to_mpa = 2.0\n") == "(accepted)");
}

TEST_CASE("the stages' e-log sigma_v analysis: loading from stage 0, unloading from the largest stress") {
  std::vector<OedometerRecord> rec;
  auto add = [&](double s, double e, bool unloading) {
    OedometerRecord r;
    r.stage = static_cast<int>(rec.size());
    r.sigma_v = s;
    r.void_ratio = e;
    r.unloading = unloading;
    rec.push_back(r);
  };
  // Flat to 4 MPa, then C_c = 0.2; unloading with C_s = 0.01.
  for (const double s : {1e6, 2e6, 4e6}) add(s, 0.3 - 0.01 * std::log10(s / 1e6), false);
  const double ey = rec.back().void_ratio;
  for (const double s : {8e6, 16e6}) add(s, ey - 0.2 * std::log10(s / 4e6), false);
  const double ec = rec.back().void_ratio;
  for (const double s : {8e6, 4e6}) add(s, ec + 0.01 * std::log10(16e6 / s), true);
  const CompressionCurve c = analyse_stages(rec);
  CHECK(c.yield_stress == doctest::Approx(4e6));
  CHECK(c.cc.index == doctest::Approx(0.2));
  CHECK(c.cc.points == 3);
  CHECK(c.cs.index == doctest::Approx(0.01));
  CHECK(c.cs.points == 3);
  const auto j = stages_json(rec);
  REQUIRE(j.size() == 7);
  CHECK(j[0]["kind"] == "compaction");
  CHECK(j[5]["kind"] == "unload");
}
