// Tests as units of work (lib/app/plan.hpp, test_unit.hpp, merge.hpp): spec
// files that round-trip bit-exact, plan + run each + merge giving the
// campaign's files, missing tests named, mixed scenarios and builds refused.
#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "app/campaign.hpp"
#include "app/merge.hpp"
#include "app/plan.hpp"
#include "format/protocol_blob.hpp"
#include "app/test_lock.hpp"
#include "app/test_unit.hpp"
#include "format/file_io.hpp"

using namespace breccia;
namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void spit(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::string fresh(const std::string& name) {
  const std::string d = std::string(BRECCIA_BINARY_DIR) + "/" + name;
  fs::remove_all(d);
  return d;
}

// Two short tests: series A of the quick campaign at 1 and 2 MPa.
Scenario two_tests() {
  Scenario sc = quick_scenario(paper_scenario());
  sc.series = {'A'};
  sc.sigma3_mpa = {1.0, 2.0};
  return sc;
}

// Replaces the first `from` in a file by `to`.
void edit(const std::string& path, const std::string& from, const std::string& to) {
  std::string s = slurp(path);
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  s.replace(at, from.size(), to);
  spit(path, s);
}

}  // namespace

TEST_CASE("plan: one spec per test in campaign order; a spec file gives back the spec bit for bit") {
  const Scenario sc = two_tests();
  const Plan plan = make_plan(sc);
  REQUIRE(plan.tests.size() == 2);
  CHECK(plan.tests[0].name == "A_1MPa");
  CHECK(plan.tests[1].name == "A_2MPa");
  const std::string dir = fresh("test-plan-files");
  write_plan(plan, dir);
  CHECK(slurp(dir + "/tests.txt") == "specs/A_1MPa.json\nspecs/A_2MPa.json\n");
  const Plan back = read_plan(dir);
  REQUIRE(back.tests.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    const PlannedTest& t = back.tests[k];
    INFO(t.name);
    // The spec read back encodes to the bytes of the one the campaign builds.
    const BiaxialSpec want = sc.test_spec('A', plan.tests[k].sigma3_mpa, 0);
    CHECK(encode_protocol({t.spec, BiaxialState{}, true}) == encode_protocol({want, BiaxialState{}, true}));
    CHECK(t.spec_hash == plan.tests[k].spec_hash);
    CHECK(t.scenario_hash == plan.scenario_hash);
    CHECK(t.layout_hash == build_layout_hash());
    CHECK(t.sigma3_mpa == plan.tests[k].sigma3_mpa);
  }
  // One changed digit of the blob: refused, naming the file and the hash.
  const std::string spec = dir + "/specs/A_1MPa.json";
  std::string text = slurp(spec);
  const auto at = text.find("\"protocol_blob\": \"") + 40;
  text[at] = text[at] == '0' ? '1' : '0';
  spit(dir + "/bad.json", text);
  CHECK_THROWS_WITH(read_test_spec(dir + "/bad.json"), doctest::Contains("does not match spec_hash"));
  spit(dir + "/not.json", "{\"format\": \"something else\"}");
  CHECK_THROWS_WITH(read_test_spec(dir + "/not.json"), doctest::Contains("is not a breccia test spec"));
}

TEST_CASE("scenario hash: the physics of the campaign, not which tests or which kernel") {
  const Scenario sc = two_tests();
  const std::string h = scenario_hash(sc);
  Scenario other = sc;
  other.sigma3_mpa = {0.5};
  other.seeds = 3;
  other.first_seed = 2;
  other.series = {'A', 'B'};
  other.series_a.step.simd = SimdLevel::scalar;
  CHECK(scenario_hash(other) == h);
  other.series_b.material.mu = 0.4;
  CHECK(scenario_hash(other) != h);
  CHECK(scenario_hash(quick_scenario(paper_literal_scenario())) != h);
  // A plan folder of another scenario is not replaced without force.
  const std::string dir = fresh("test-plan-replace");
  write_plan(make_plan(sc), dir);
  const std::string before = slurp(dir + "/plan.json");
  CHECK_THROWS_WITH(write_plan(make_plan(other), dir), doctest::Contains("holds the plan of another scenario"));
  CHECK(slurp(dir + "/plan.json") == before);
  write_plan(make_plan(other), dir, true);
  CHECK(slurp(dir + "/plan.json") != before);
}

TEST_CASE("plan + run each + merge: the campaign's files; missing tests named; mixed runs refused") {
  const Scenario sc = two_tests();
  const Plan plan = make_plan(sc);
  const std::string dir = fresh("test-plan-units");
  write_plan(plan, dir);
  const TestResult r0 = run_planned_test(plan.tests[0], dir + "/A_1MPa", 1, -1);
  REQUIRE(r0.error.empty());
  CHECK(unit_status(plan.tests[0], dir + "/A_1MPa").state == UnitState::complete);

  // One test not run, then one stopped halfway (files but no summary).
  MergeReport rep = merge_campaign(dir);
  CHECK(rep.results.size() == 1);
  REQUIRE(rep.missing.size() == 1);
  CHECK(rep.missing[0].first == "A_2MPa");
  CHECK(rep.missing[0].second.find("not run") == 0);
  CHECK(slurp(dir + "/table3.md").find("- A_2MPa: not run") != std::string::npos);
  fs::create_directories(dir + "/A_2MPa");
  spit(dir + "/A_2MPa/curves.csv", "step\n0\n");
  rep = merge_campaign(dir);
  REQUIRE(rep.missing.size() == 1);
  CHECK(rep.missing[0].second.find("incomplete: no summary.json") == 0);

  const TestResult r1 = run_planned_test(plan.tests[1], dir + "/A_2MPa", 1, -1);
  REQUIRE(r1.error.empty());
  rep = merge_campaign(dir);
  CHECK(rep.results.size() == 2);
  CHECK(rep.missing.empty());
  CHECK(rep.results[0].state_hash == r0.state_hash);
  CHECK(rep.results[1].phi_peak_deg == r1.phi_peak_deg);  // JSON keeps doubles exactly

  // The campaign path writes the same files, byte for byte.
  CampaignOptions opt;
  opt.out_dir = fresh("test-plan-campaign");
  opt.jobs = 2;
  const auto res = run_campaign(sc, opt);
  REQUIRE(res.size() == 2);
  for (const char* f : {"table3.csv", "table3.md", "manifest.json", "plan.json", "tests.txt", "specs/A_1MPa.json",
                        "A_1MPa/curves.csv", "A_1MPa/breaks.csv", "A_1MPa/final.brc", "A_2MPa/peak.brc",
                        "A_2MPa/spec.json"}) {
    INFO(f);
    CHECK(slurp(opt.out_dir + "/" + f) == slurp(dir + "/" + f));
  }

  // A test folder from another scenario: refused, nothing written.
  const std::string table = slurp(dir + "/table3.csv"), spec = dir + "/A_2MPa/spec.json";
  const std::string spec_text = slurp(spec);
  Scenario other = sc;
  other.series_a.material.mu = 0.4;
  spit(spec, test_spec_json(make_plan(other).tests[1]));
  CHECK_THROWS_WITH_AS(merge_campaign(dir), doctest::Contains("A_2MPa: a run of another scenario"), MergeError);
  CHECK(slurp(dir + "/table3.csv") == table);
  spit(spec, spec_text);
  // A test run by a build of another state layout: refused.
  const std::string summary = dir + "/A_1MPa/summary.json", summary_text = slurp(summary);
  edit(summary, build_layout_hash(), "0x0000000000000001");
  CHECK_THROWS_WITH_AS(merge_campaign(dir), doctest::Contains("another state layout"), MergeError);
  spit(summary, summary_text);
  CHECK(merge_campaign(dir).missing.empty());
}

TEST_CASE("a planned sample's summary says which sample it is") {
  Scenario sc = quick_scenario(paper_scenario());
  sc.series = {'A'};
  sc.sigma3_mpa = {1.0};
  sc.seeds = 2;
  const Plan plan = make_plan(sc);
  REQUIRE(plan.tests.size() == 2);
  CHECK(plan.tests[1].name == "A_1MPa_s2");
  const std::string dir = fresh("test-plan-seeds");
  const TestResult r = run_planned_test(plan.tests[1], dir, 1, -1);
  REQUIRE(r.error.empty());
  std::ifstream f(dir + "/summary.json");
  const auto j = nlohmann::json::parse(f);
  CHECK(j.at("seed_index").get<int>() == 1);
  CHECK(j.at("seed").get<std::uint64_t>() == plan.tests[1].seed);
  CHECK(j.at("layout_hash").get<std::string>() == build_layout_hash());
}

TEST_CASE("test names: never two alike, never a path out of the plan's folder; refused before a file is written") {
  Scenario sc = two_tests();
  sc.sigma3_mpa = {1.0, 1.0000000001};
  CHECK_THROWS_WITH_AS(make_plan(sc), doctest::Contains("1 and 1.0000000001 make one test name"),
                       std::invalid_argument);
  sc.sigma3_mpa = {1.0};
  sc.series = {'A', 'A'};
  CHECK_THROWS_WITH_AS(make_plan(sc), doctest::Contains("\"A\" is given twice"), std::invalid_argument);
  // A plan made by hand: a name that leaves the folder, or two alike.
  Plan plan = make_plan(two_tests());
  const std::string dir = fresh("test-plan-names");
  plan.tests[1].name = "../escaped";
  CHECK_THROWS_WITH_AS(write_plan(plan, dir), doctest::Contains("test name = \"../escaped\" cannot name a folder"),
                       std::invalid_argument);
  plan.tests[1].name = plan.tests[0].name;
  CHECK_THROWS_WITH_AS(write_plan(plan, dir), doctest::Contains("two tests named A_1MPa"), std::invalid_argument);
  CHECK_FALSE(fs::exists(dir));
  // A spec file whose name (in its blob too, the hash made to match) would
  // leave the folder is refused when read.
  PlannedTest t = make_plan(two_tests()).tests[0];
  t.name = t.spec.name = "../../x";
  t.blob = encode_protocol({t.spec, BiaxialState{}, true});
  t.spec_hash = hex64(xxh3({reinterpret_cast<const std::uint8_t*>(t.blob.data()), t.blob.size()}));
  fs::create_directories(dir);
  spit(dir + "/evil.json", test_spec_json(t));
  CHECK_THROWS_WITH(read_test_spec(dir + "/evil.json"), doctest::Contains("name = \"../../x\" cannot name a folder"));
}

TEST_CASE("a test folder another run holds is refused, untouched; the lock goes with its holder") {
  const Plan plan = make_plan(two_tests());
  const std::string dir = fresh("test-plan-lock");
  fs::create_directories(dir);
  spit(dir + "/summary.json", "{}");
  spit(dir + "/error.txt", "earlier\n");
  {
    const TestFolderLock held(dir);
    CHECK(fs::exists(dir + "/.breccia.lock"));
    CHECK_THROWS_WITH_AS(TestFolderLock{dir}, doctest::Contains((dir + ": already running").c_str()), AlreadyRunning);
    CHECK_THROWS_AS(run_planned_test(plan.tests[0], dir, 1, -1), AlreadyRunning);
    // (a run would have removed these first)
    CHECK(slurp(dir + "/summary.json") == "{}");
    CHECK(slurp(dir + "/error.txt") == "earlier\n");
    CHECK_FALSE(fs::exists(dir + "/spec.json"));
  }
  CHECK_FALSE(fs::exists(dir + "/.breccia.lock"));
  // One left by a killed process is taken over.
  spit(dir + "/.breccia.lock", "");
  { const TestFolderLock again(dir); }
  CHECK_FALSE(fs::exists(dir + "/.breccia.lock"));
}

namespace {

// A planned folder of one short test (not run), for the edits below.
std::string planned(const char* name) {
  Scenario sc = two_tests();
  sc.sigma3_mpa = {1.0};
  const std::string dir = fresh(name);
  write_plan(make_plan(sc), dir);
  return dir;
}

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("a spec file cannot be edited into a lie: each field is checked against the blob or by fields_hash") {
  const std::string dir = planned("test-plan-edits"), spec = dir + "/specs/A_1MPa.json";
  const std::string text = slurp(spec);
  REQUIRE(read_test_spec(spec).seed_index == 0);
  struct Edit {
    const char *from, *to, *says;
  };
  const Edit edits[] = {
      {"\"series\": \"A\"", "\"series\": \"B\"", "fields_hash"},
      {"\"series\": \"A\"", "\"series\": \"C\"", "series: \"C\" is not A, B or B-inf"},
      {"\"sigma3_mpa\": 1.0", "\"sigma3_mpa\": 99.0", "sigma3_mpa 99.000000 differs from the protocol_blob's"},
      {"\"sigma3_mpa\": 1.0", "\"sigma3_mpa\": \"1\"", "sigma3_mpa: expected a number, got a string"},
      {"\"seed_index\": 0", "\"seed_index\": 7", "fields_hash"},
      {"\"seed_index\": 0", "\"seed_index\": 7.5", "seed_index: expected an integer, got the number 7.5"},
      {"\"seed_index\": 0", "\"seed_index\": -1", "seed_index: -1 is out of range [0, 2147483647]"},
      {"\"seed\": 1", "\"seed\": -5", "seed: -5 is out of range [0, 18446744073709551615]"},
      {"\"seed\": 1", "\"seed\": 1e308", "seed: expected an integer, got the number 1e+308"},
      {"\"seed\": 1", "\"seed\": 2", "seed 2 differs from the protocol_blob's 1"},
      {"\"checkpoint_every\": 0", "\"checkpoint_every\": -1", "checkpoint_every: -1 is out of range"},
      {"\"checkpoint_every\": 0", "\"checkpoint_every\": 100", "fields_hash"},
      {"\"quick\": true", "\"quick\": false", "fields_hash"},
      {"\"mu\": 0.5", "\"mu\": 0.4", "fields_hash"},
      {"\"shear\": true", "\"shear\": false", "shear false differs from the protocol_blob's true"},
      {"\"name\": \"A_1MPa\"", "\"name\": 5", "name: expected a string, got the integer 5"},
  };
  for (const Edit& e : edits) {
    INFO(e.to);
    const auto at = text.find(e.from);
    REQUIRE(at != std::string::npos);
    std::string t = text;
    t.replace(at, std::strlen(e.from), e.to);
    spit(spec, t);
    const std::string why = refusal([&] { read_test_spec(spec); });
    CHECK(why.find(spec) != std::string::npos);
    CHECK(why.find(e.says) != std::string::npos);
    // run --test reads the spec first: nothing is run, no folder made.
    CHECK(refusal([&] { read_plan(dir); }) != "(accepted)");
    CHECK_FALSE(fs::exists(dir + "/A_1MPa"));
  }
  spit(spec, text);
  CHECK(read_plan(dir).tests.size() == 1);
}

TEST_CASE("a plan's hashes are verified; a test listed twice and an empty list are refused, nothing written") {
  const std::string dir = planned("test-plan-manifest"), manifest = dir + "/plan.json";
  const std::string text = slurp(manifest);
  auto merge_refused = [&](const char* says) {
    const std::string why = refusal([&] { merge_campaign(dir); });
    INFO(why);
    CHECK(why.find(manifest) != std::string::npos);
    CHECK(why.find(says) != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/table3.csv"));
    CHECK_FALSE(fs::exists(dir + "/manifest.json"));
  };
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
  j["layout_hash"] = "0x1";
  spit(manifest, j.dump(2));
  merge_refused("layout_hash 0x1 differs from that of spec specs/A_1MPa.json");
  j = nlohmann::ordered_json::parse(text);
  j["breccia_version"] = "9.9.9";
  spit(manifest, j.dump(2));
  merge_refused("breccia_version 9.9.9 differs");
  j = nlohmann::ordered_json::parse(text);
  j["tests"].push_back(j["tests"][0]);
  spit(manifest, j.dump(2));
  merge_refused("test A_1MPa is listed twice (tests[1])");
  j = nlohmann::ordered_json::parse(text);
  j["tests"] = nlohmann::ordered_json::array();
  spit(manifest, j.dump(2));
  merge_refused("tests: expected a non-empty array");
  j = nlohmann::ordered_json::parse(text);
  j["tests"][0]["spec"] = "specs/../specs/A_1MPa.json";
  spit(manifest, j.dump(2));
  merge_refused("tests[0].spec");
  j = nlohmann::ordered_json::parse(text);
  j["tests"][0]["spec_hash"] = "0x0000000000000001";
  spit(manifest, j.dump(2));
  merge_refused("is not the one planned");
  spit(manifest, text);
  CHECK(read_plan(dir).tests.size() == 1);
}

TEST_CASE("an unreadable summary is a missing test (exit 3 in the CLI), not another build's") {
  Scenario sc = two_tests();
  sc.sigma3_mpa = {1.0};
  const Plan plan = make_plan(sc);
  const std::string dir = fresh("test-plan-summary");
  write_plan(plan, dir);
  REQUIRE(run_planned_test(plan.tests[0], dir + "/A_1MPa", 1, -1).error.empty());
  const std::string summary = dir + "/A_1MPa/summary.json", good = slurp(summary);
  for (const std::string bad : {"{\"name\": 5}", "[]", "{\"layout_hash\": 7}", "not json"}) {
    INFO(bad);
    spit(summary, bad);
    const UnitStatus st = unit_status(plan.tests[0], dir + "/A_1MPa");
    CHECK(st.state == UnitState::missing);
    CHECK(st.reason.find("unreadable summary") != std::string::npos);
    const MergeReport rep = merge_campaign(dir);
    REQUIRE(rep.missing.size() == 1);
    CHECK(rep.missing[0].second.find("unreadable summary") != std::string::npos);
  }
  // Whole but with a field of another type: missing too, naming the field.
  std::string t = good;
  t.replace(t.find("\"bodies\": "), 10, "\"bodies\": -");
  spit(summary, t);
  const MergeReport rep = merge_campaign(dir);
  REQUIRE(rep.missing.size() == 1);
  CHECK(rep.missing[0].second.find("bodies: -") != std::string::npos);
  spit(summary, good);
  CHECK(merge_campaign(dir).missing.empty());
}
