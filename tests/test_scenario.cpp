// Scenario files: every bad input names the file, the key, the value and the
// allowed range; unknown keys are errors (a typo must not pass silently).
#include <doctest/doctest.h>

#include <string>

#include "io/scenario.hpp"

using namespace breccia;

namespace {
std::string error_of(const std::string& toml) {
  try {
    parse_scenario(toml, "t.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return {};
}
}  // namespace

TEST_CASE("valid scenarios parse, with defaults and overrides") {
  const Scenario s = parse_scenario(
      "name = \"x\"\n[campaign]\nseries = [\"B\"]\nsigma3_mpa = [2.0]\n[generation]\ncount = 40\n"
      "[series.B]\nlambda = 3.0\nsigma_t_mpa = 10.0\n",
      "t.toml");
  CHECK(s.name == "x");
  CHECK(s.series == std::vector<char>{'B'});
  CHECK(s.series_b.generation.count == 40);
  CHECK(s.series_b.breakage.lambda == 3.0);
  CHECK(s.series_b.breakage.strength.sigma_t == 10e6);
  CHECK(s.test_spec('B', 2.0).compaction.sigma3 == 2e6);
}

TEST_CASE("bad scenarios are rejected with a message naming file, key and range") {
  auto e = error_of("[generation]\ncount = -3\n");
  CHECK(e.find("t.toml:2") != std::string::npos);
  CHECK(e.find("generation.count") != std::string::npos);
  CHECK(e.find("out of range") != std::string::npos);
  e = error_of("[material]\nkn = \"stiff\"\n");
  CHECK(e.find("material.kn") != std::string::npos);
  CHECK(e.find("number") != std::string::npos);
  e = error_of("[material]\nkn = nan\n");
  CHECK(e.find("material.kn") != std::string::npos);
  e = error_of("[materal]\nkn = 1.0\n");
  CHECK(e.find("unknown key 'materal'") != std::string::npos);
  e = error_of("[boundary]\nkind = \"sphere\"\n");
  CHECK(e.find("allowed") != std::string::npos);
  CHECK(e.find("flexible") != std::string::npos);
  e = error_of("[generation]\ndiameter_m = [0.4, 0.2]\n");
  CHECK(e.find("diameter_m") != std::string::npos);
  e = error_of("[campaign\n");
  CHECK(e.find("t.toml:1") != std::string::npos);
  e = error_of("[series.C]\ndt = 1.0\n");
  CHECK(e.find("unknown key 'series.C'") != std::string::npos);
  // A float where an integer belongs, far out of int64 range (a fuzzer find).
  e = error_of("[compaction]\nmin_steps = 2.0e96\n");
  CHECK(e.find("compaction.min_steps must be an integer") != std::string::npos);
  e = error_of("[shear]\nfinal_strain = 0.9\n");
  CHECK(e.find("[1e-06, 0.5]") != std::string::npos);
}

TEST_CASE("a missing scenario file is a clear error") {
  CHECK_THROWS_WITH_AS(load_scenario("/nonexistent/x.toml"), doctest::Contains("cannot open"), ScenarioError);
}
