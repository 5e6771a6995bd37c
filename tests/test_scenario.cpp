// Scenario files: every bad input names the file, the key, the value and the
// allowed range; unknown keys are errors (a typo must not pass silently).
#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include "format/file_io.hpp"

#include "app/path_name.hpp"
#include "app/scenario.hpp"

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
  // An element of an array: its index, and what is wrong with it (its type
  // is not "out of range").
  e = error_of("[campaign]\nsigma3_mpa = [\"1\"]\n");
  CHECK(e.find("t.toml:2:15: campaign.sigma3_mpa[0] must be a number (MPa), not a string") != std::string::npos);
  e = error_of("[campaign]\nsigma3_mpa = [1.0, 2e9]\n");
  CHECK(e.find("campaign.sigma3_mpa[1] = 2e+09 is out of range [1e-06, 10000] MPa") != std::string::npos);
  e = error_of("[campaign]\nseries = [\"A\", \"C\"]\n");
  CHECK(e.find("campaign.series[1] = \"C\"; allowed: \"A\", \"B\", \"B-inf\"") != std::string::npos);
  e = error_of("[campaign]\nseries = [1]\n");
  CHECK(e.find("campaign.series[0] must be a string, not an integer") != std::string::npos);
}

TEST_CASE("rules between keys name the file, line, key and values") {
  auto error_of = [](const char* text) {
    try {
      parse_scenario(text, "s.toml");
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // campaign.stages was decided by its length: ["compaction", "compaction"] ran shear.
  CHECK(error_of("[campaign]\nstages = [\"compaction\", \"compaction\"]\n") ==
        "s.toml:2:10: campaign.stages must be [\"compaction\"] or [\"compaction\", \"shear\"]");
  CHECK(error_of("[campaign]\nstages = [\"shear\"]\n").find("campaign.stages must be") != std::string::npos);
  CHECK_FALSE(parse_scenario("[campaign]\nstages = [\"compaction\"]\n", "s.toml").shear);
  CHECK(parse_scenario("[campaign]\nstages = [\"compaction\", \"shear\"]\n", "s.toml").shear);
  CHECK(error_of("[generation]\ndiameter_m = [0.02, 0.01]\n") ==
        "s.toml:2:14: generation.diameter_m = [0.02, 0.01] must be [min, max] with min <= max (m)");
  CHECK(error_of("[generation]\nvertices = [8, 5]\n") ==
        "s.toml:2:12: generation.vertices = [8, 5] must be [min, max] with min <= max");
  CHECK(error_of("[compaction]\nmin_steps = 900\nmax_steps = 800\n") ==
        "s.toml:3:13: compaction.max_steps = 800 is below min_steps = 900 (max_steps must be >= min_steps)");
}

TEST_CASE("a missing scenario file is a clear error") {
  CHECK_THROWS_WITH_AS(load_scenario("/nonexistent/x.toml"), doctest::Contains("cannot open"), ScenarioError);
}

TEST_CASE("scenario reads are bounded: devices, fifos, directories and huge files are refused unread") {
  // /dev/zero used to be read until memory ran out, a fifo to block forever.
  CHECK_THROWS_WITH_AS(load_scenario("/dev/zero"), doctest::Contains("not a regular file"), ScenarioError);
  CHECK_THROWS_WITH_AS(read_scenario_text("/tmp"), doctest::Contains("not a regular file"), FileError);
  const std::string dir = std::string(BRECCIA_BINARY_DIR) + "/test_scenario_bounds";
  std::filesystem::create_directories(dir);
  const std::string fifo = dir + "/fifo.toml";
  std::filesystem::remove(fifo);
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK_THROWS_WITH_AS(load_scenario(fifo), doctest::Contains("not a regular file"), ScenarioError);
  // One byte over the cap: refused by its size, before a byte is parsed.
  const std::string big = dir + "/big.toml";
  {
    std::FILE* f = std::fopen(big.c_str(), "wb");
    REQUIRE(f);
    REQUIRE(::ftruncate(::fileno(f), static_cast<off_t>(kMaxScenarioBytes + 1)) == 0);
    std::fclose(f);
  }
  CHECK_THROWS_WITH_AS(load_scenario(big), doctest::Contains("exceeds the limit of 1048576"), ScenarioError);
  // A file that sets nothing is refused (the embedded campaign needs no file).
  for (const char* text : {"", "\n  \n", "# only a comment\n\t# and another\n"}) {
    const std::string empty = dir + "/empty.toml";
    std::ofstream(empty) << text;
    CHECK_THROWS_WITH_AS(load_scenario(empty), doctest::Contains((empty + ": sets no key (an empty scenario)").c_str()),
                         ScenarioError);
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("calibration keys: scales applied once, B-inf from B, bad values named") {
  const Scenario s = parse_scenario(
      "[campaign]\nseries = [\"A\", \"B-inf\"]\nseeds = 3\n[material]\ncontact_stiffness_scale = 4.0\n"
      "scale_bond_stiffness = false\n[series.B]\nlambda = 2.0\nstrength_scale = 5.0\nbond_width = 0.5\n"
      "[boundary]\nservo_integral = 10.0\n",
      "t.toml");
  CHECK(s.series == std::vector<char>{'A', 'I'});
  CHECK(s.seeds == 3);
  // s_k = 4: kn x 4, dt / 2, damping x 2 (exact in binary: powers of two).
  CHECK(s.series_a.material.kn == 8e7);
  CHECK(s.series_a.step.dt == 1.6e-4);
  CHECK(s.series_a.step.damp_t == 150.0);
  CHECK(s.series_b.step.dt == 0.76e-4);
  // Bonds keep the tabled kn: lambda / s_k on the scaled kn.
  CHECK(s.series_b.breakage.lambda == 0.5);
  CHECK(s.series_b.breakage.strength.sigma_t == 7e6);
  CHECK(s.series_b.breakage.strength_scale == 5.0);
  CHECK(s.series_b.breakage.width == 0.5);
  CHECK(s.series_a.boundary.servo_integral == 10.0);
  // B-inf is B with bonds that never break.
  CHECK(s.series_binf.breakage.enabled);
  CHECK(s.series_binf.breakage.unbreakable);
  CHECK(s.series_binf.breakage.lambda == 0.5);
  CHECK(s.series_binf.breakage.strength.sigma_t >= 1e30);
  CHECK(s.test_spec('I', 1.0, 2).name == "B-inf_1MPa_s3");
  CHECK(s.test_spec('I', 1.0, 2).generation.seed == s.series_binf.generation.seed + 2);

  auto e = error_of("[material]\ncontact_stiffness_scale = 0.0\n");
  CHECK(e.find("material.contact_stiffness_scale") != std::string::npos);
  CHECK(e.find("out of range") != std::string::npos);
  e = error_of("[series.B]\nbond_width = 1.5\n");
  CHECK(e.find("series.B.bond_width") != std::string::npos);
  e = error_of("[series.B]\nstrength_scale = -1\n");
  CHECK(e.find("series.B.strength_scale") != std::string::npos);
  e = error_of("[campaign]\nseries = [\"C\"]\n");
  CHECK(e.find("campaign.series") != std::string::npos);
  e = error_of("[campaign]\nseeds = 0\n");
  CHECK(e.find("campaign.seeds") != std::string::npos);
  e = error_of("[boundary]\nservo_integral = -2.0\n");
  CHECK(e.find("boundary.servo_integral") != std::string::npos);
}

TEST_CASE("the bond strength law, many cells and the derived time step: keys read, bad values named") {
  const Scenario s = parse_scenario(
      "[campaign]\nseries = [\"B\", \"B-inf\"]\n[generation]\ncount = 4\n"
      "[series.B]\nsubparticles = [32, 32]\ndt_critical_fraction = 0.4\nweibull_modulus = 5.0\n"
      "weibull_reference_diameter_m = 0.3\n",
      "t.toml");
  const WeibullStrength& w = s.series_b.breakage.weibull;
  CHECK(w.modulus == 5.0);
  CHECK(w.reference_diameter == 0.3);
  CHECK(w.exponent() == 0.4);  // 2/m, the 2D weakest-link exponent
  CHECK(s.series_b.breakage.k_max == 32);
  CHECK_FALSE(s.series_binf.breakage.weibull.on());  // B-inf's bonds never break: no scatter
  // The test's dt is derived from its assembly (a campaign plans with it).
  const BiaxialSpec t = s.test_spec('B', 1.0);
  CHECK(t.step.dt != s.series_b.step.dt);
  CHECK(t.step.dt > 0.0);
  CHECK(parse_scenario("[series.B]\nweibull_modulus = 5.0\nweibull_reference_diameter_m = 0.3\nsize_exponent = 1.5\n",
                       "t.toml").series_b.breakage.weibull.exponent() == 1.5);
  // Off unless set: the paper's series have no law and their dt as tabled.
  CHECK_FALSE(parse_scenario("", "t.toml").series_b.breakage.weibull.on());

  auto error_of = [](const std::string& text) {
    try {
      parse_scenario(text, "s.toml");
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string d0 = "weibull_reference_diameter_m = 0.3\n";
  CHECK(error_of("[series.B]\nweibull_modulus = 0.0\n" + d0) ==
        "s.toml:2:19: series.B.weibull_modulus = 0 is out of range [0.5, 100] (Weibull modulus m)");
  CHECK(error_of("[series.B]\nweibull_modulus = -3.0\n" + d0).find("series.B.weibull_modulus = -3 is out of range") !=
        std::string::npos);
  CHECK(error_of("[series.B]\nweibull_modulus = 5.0\nweibull_reference_diameter_m = 0.0\n") ==
        "s.toml:3:32: series.B.weibull_reference_diameter_m = 0 is out of range [1e-06, 1000] m");
  CHECK(error_of("[series.B]\nweibull_modulus = 5.0\nweibull_reference_diameter_m = 5000.0\n")
            .find("series.B.weibull_reference_diameter_m = 5000 is out of range") != std::string::npos);
  CHECK(error_of("[series.B]\nweibull_modulus = 5.0\n" + d0 + "size_exponent = -1.0\n")
            .find("series.B.size_exponent = -1 is out of range [0, 10]") != std::string::npos);
  auto names = [&](const std::string& text, const char* what) {
    return error_of(text).find(what) != std::string::npos;
  };
  CHECK(names("[series.B]\nweibull_modulus = 5.0\n", "series.B.weibull_modulus needs weibull_reference_diameter_m"));
  CHECK(names("[series.B]\n" + d0, "series.B.weibull_reference_diameter_m needs weibull_modulus"));
  CHECK(names("[series.A]\nweibull_modulus = 5.0\n" + d0, "series.A.weibull_modulus needs breakage = true"));
  CHECK(names("[series.B]\nsubparticles = [2, 65]\n", "series.B.subparticles[1] = 65 is out of range [1, 64]"));
  CHECK(error_of("[series.B]\nsubparticles = [64, 64]\n") == "accepted");
  CHECK(names("[series.B]\ndt_critical_fraction = 0.0\n", "series.B.dt_critical_fraction = 0 is out of range"));
  CHECK(error_of("[series.B]\ndt = 1e-4\ndt_critical_fraction = 0.5\n")
            .find("series.B.dt_critical_fraction and dt are both set") != std::string::npos);
  // B-inf inherits B's fraction unless it sets its own dt.
  const Scenario f = parse_scenario("[series.B]\ndt_critical_fraction = 0.5\n[series.B-inf]\ndt = 1e-5\n", "t.toml");
  CHECK(f.series_b.dt_critical_fraction == 0.5);
  CHECK(f.series_binf.dt_critical_fraction == 0.0);
  CHECK(f.series_binf.step.dt == 1e-5);
}

TEST_CASE("a scenario's name is one path component: the refusal names the file, the key and the value") {
  CHECK(error_of("name = \"..\"\n") ==
        "t.toml:1:8: name = \"..\" cannot name a folder or file: it holds \"..\" (a name is one path component: "
        "not empty, no '/' or '\\', no \"..\", no control characters)");
  CHECK(error_of("name = \"../../escaped\"\n").find("name = \"../../escaped\" cannot name a folder or file: it holds "
                                                     "a path separator '/'") != std::string::npos);
  CHECK(error_of("name = \"\"\n").find("t.toml:1:8: name = \"\" cannot name a folder or file: it is empty") == 0);
  CHECK(error_of("name = \"a\\\\b\"\n").find("path separator '\\'") != std::string::npos);
  CHECK(error_of("name = \"x\\u0001y\"\n").find("name = \"x\\u0001y\" cannot name a folder or file: it holds a "
                                                 "control character (byte 0x01)") != std::string::npos);
  CHECK(error_of("name = \"" + std::string(kMaxPathNameBytes + 1, 'n') + "\"\n").find("bytes long") !=
        std::string::npos);
  CHECK(parse_scenario("name = \"small-2.0 é\"\n", "t.toml").name == "small-2.0 é");
  CHECK(path_name_fault(".") != "");
  CHECK(path_name_fault("a..b") != "");
  CHECK(path_name_fault(".hidden") == "");
}

TEST_CASE("tests that would share a name (and a folder) are refused: a series or a pressure twice, or two alike") {
  CHECK(error_of("[campaign]\nsigma3_mpa = [1.0, 1.0]\n") ==
        "t.toml:2:14: campaign.sigma3_mpa = [1, 1]: 1 is given twice (each confining pressure once)");
  CHECK(error_of("[campaign]\nsigma3_mpa = [2.0, 1.0, 1.0000000001]\n") ==
        "t.toml:2:14: campaign.sigma3_mpa = [2, 1, 1.0000000001]: 1 and 1.0000000001 make one test name "
        "(\"1MPa\"): give pressures that differ within 6 significant digits");
  CHECK(error_of("[campaign]\nseries = [\"A\", \"B\", \"A\"]\n") ==
        "t.toml:2:10: campaign.series = [\"A\", \"B\", \"A\"]: \"A\" is given twice (each series once)");
  // Pressures apart in their sixth digit have names apart.
  const Scenario s = parse_scenario("[campaign]\nsigma3_mpa = [1.0, 1.00001, 0.5]\n", "t.toml");
  CHECK(s.test_spec('A', 1.00001).name == "A_1.00001MPa");
  CHECK(sigma3_clash({1.0, 1.00001, 0.5}) == "");
  CHECK(repeated_series({'A', 'B', 'I'}) == "");
}

TEST_CASE("every scenario in examples/ loads") {
  // An example that drifts from the keys (a renamed key, a value out of its
  // range) fails here, not in a user's first run.
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(BRECCIA_SOURCE_DIR) + "/examples")) {
    if (e.path().extension() != ".toml") continue;
    INFO(e.path().string());
    Scenario sc;
    CHECK_NOTHROW(sc = load_scenario(e.path().string()));
    CHECK_FALSE(sc.name.empty());
    ++n;
  }
  CHECK(n >= 10);
}
