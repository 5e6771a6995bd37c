// Oedometer compression through the C API: a unit made from an oedometer
// scenario's def is the CLI's planned unit (the same state hash, stages.csv's
// rows); its status and stages; its checkpoint loads into any handle and
// finishes with the same bits; its run record replays; bad defs, stresses
// that do not rise and blobs that do not fit are refused, naming what is
// wrong and changing nothing.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "breccia/breccia.h"
#include "app/oedometer_plan.hpp"
#include "app/oedometer_run.hpp"
#include "app/scenario.hpp"
#include "format/checkpoint.hpp"
#include "test_dir.hpp"

using namespace breccia;

namespace {

std::string last() { return brc_last_error_message(); }

// A small box of 24 series B grains, 0.5 then 1 MPa and back (three stages).
const char* kTiny = R"(name = "tiny-oedometer"
test = "oedometer"
[campaign]
series = ["B"]
[oedometer]
stresses_mpa = [0.5, 1.0]
tolerance = 0.02
balance = 0.02
min_stage_steps = 300
max_stage_steps = 20000
[material]
kn = 1.0e8
ks = 1.0e8
[generation]
count = 24
region = "box"
seed = 3
[boundary]
servo_integral = 0.0
max_wall_speed = 20.0
[compaction]
friction = 0.0
min_steps = 500
max_steps = 60000
tolerance = 0.02
balance = 0.02
[series.B]
dt_critical_fraction = 0.2
sigma_t_mpa = 1.0
sigma_c_mpa = 10.0
cohesion_mpa = 2.0
)";

struct Scn {
  brc_scenario* s = nullptr;
  explicit Scn(const char* toml) { REQUIRE(brc_scenario_load_string(toml, &s) == BRC_OK); }
  ~Scn() { brc_scenario_destroy(s); }
};

struct Handle {
  brc_world* w = nullptr;
  ~Handle() {
    if (w) brc_world_destroy(w);
  }
};

std::string hash_of(const brc_world* w) {
  char b[17];
  REQUIRE(brc_world_state_hash_hex(w, b, sizeof b) == BRC_OK);
  return b;
}

brc_oedometer_status status_of(const brc_world* w) {
  brc_oedometer_status s;
  REQUIRE(brc_world_get_oedometer_status(w, &s) == BRC_OK);
  return s;
}

std::vector<brc_oedometer_stage> stages_of(const brc_world* w) {
  int32_t n = 0;
  REQUIRE(brc_world_get_oedometer_stages(w, 0, nullptr, &n) == BRC_OK);
  std::vector<brc_oedometer_stage> v(static_cast<std::size_t>(n));
  REQUIRE(brc_world_get_oedometer_stages(w, n, v.data(), &n) == BRC_OK);
  return v;
}

brc_world* unit_world(const brc_scenario* sc, int32_t index) {
  brc_oedometer_def def;
  REQUIRE(brc_scenario_get_oedometer_def(sc, index, &def) == BRC_OK);
  brc_world* w = nullptr;
  REQUIRE(brc_world_create_oedometer(sc, &def, nullptr, 0, 1, &w) == BRC_OK);
  return w;
}

// stages.csv's rows, as numbers (the kind column read as 0).
std::vector<std::vector<double>> read_stages_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(cell == "compaction" || cell == "load" || cell == "unload" ? 0.0
                                                                                                                : std::stod(cell));
    rows.push_back(v);
  }
  return rows;
}

}  // namespace

TEST_CASE("an oedometer scenario's unit through the C API is the CLI's planned unit: hash and stages") {
  Scn sc(kTiny);
  brc_scenario_info info;
  REQUIRE(brc_scenario_get_info(sc.s, &info) == BRC_OK);
  CHECK(info.tests == 1);
  Handle h;
  h.w = unit_world(sc.s, 0);
  brc_oedometer_status st = status_of(h.w);
  CHECK(st.stage == 0);
  CHECK(st.stages == 3);  // the compaction to 0.5 MPa, 1 MPa, back to 0.5 MPa
  CHECK(st.target == 0.5e6);
  CHECK(st.last_balanced == -1);
  CHECK(st.series == 'B');
  // One stage at a time: run_stage ends at the stage's end.
  int64_t n = 0;
  REQUIRE(brc_world_run_stage(h.w, INT64_MAX, &n) == BRC_OK);
  st = status_of(h.w);
  CHECK(st.stage == 1);
  CHECK(st.stage_steps == 0);
  CHECK(st.target == 1.0e6);
  CHECK(stages_of(h.w).size() == 1);
  CHECK(stages_of(h.w)[0].stage_steps == n);
  REQUIRE(brc_world_step(h.w, INT64_MAX) == BRC_OK);  // the rest, across the stages
  st = status_of(h.w);
  REQUIRE(st.done == 1);
  CHECK(st.stage == 3);
  REQUIRE(brc_world_run_stage(h.w, 10, &n) == BRC_OK);  // a finished test does not move
  CHECK(n == 0);

  // The CLI's run of the planned unit (the spec `breccia run --test` reads).
  const Scenario parsed = parse_scenario(kTiny, "tiny.toml");
  const Plan plan = make_oedometer_plan(parsed);
  REQUIRE(plan.tests.size() == 1);
  const std::string dir = fresh_test_dir("capi_oedometer", "cli");
  const TestResult r = run_oedometer_test(plan.tests[0].oedometer, dir, 1, 0, {});
  CHECK(hash_of(h.w) == r.state_hash);
  const std::vector<brc_oedometer_stage> s = stages_of(h.w);
  const auto csv = read_stages_csv(dir + "/stages.csv");
  REQUIRE(s.size() == 3);
  REQUIRE(csv.size() == s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    INFO("stage " << k);
    CHECK(s[k].stage == static_cast<int32_t>(k));
    CHECK(s[k].unloading == (k == 2 ? 1 : 0));
    CHECK(s[k].target == doctest::Approx(csv[k][2]).epsilon(1e-8));
    CHECK(s[k].sigma_v == doctest::Approx(csv[k][3]).epsilon(1e-8));
    CHECK(s[k].k0 == doctest::Approx(csv[k][6]).epsilon(1e-8));
    CHECK(s[k].void_ratio == doctest::Approx(csv[k][7]).epsilon(1e-8));
    CHECK(s[k].bonds_broken == static_cast<int32_t>(csv[k][11]));
    CHECK(s[k].hardin_br == doctest::Approx(csv[k][13]).epsilon(1e-8).scale(1e-9));
    CHECK(s[k].stage_steps == static_cast<int64_t>(csv[k][17]));
    CHECK(s[k].balanced == static_cast<int32_t>(csv[k][19]));
    if (s[k].balanced) CHECK(std::fabs(s[k].sigma_v - s[k].target) <= 0.02 * s[k].target);
  }
  CHECK(s[1].void_ratio < s[0].void_ratio);  // loading compresses
  CHECK(st.void_ratio == s[2].void_ratio);   // the status is the sample now: the last stage's end
  CHECK(st.k0 == doctest::Approx(s[2].k0));
}

TEST_CASE("an oedometer checkpoint loads into any handle and finishes with the same bits; its record replays") {
  Scn sc(kTiny);
  Handle a;
  a.w = unit_world(sc.s, 0);
  const std::string dir = fresh_test_dir("capi_oedometer", "restart");
  const std::string rec = dir + "/oedometer.brr";
  brc_record_def rd;
  brc_record_def_default(&rd);
  rd.hash_every = 100;
  rd.checkpoint_every = 1000;
  REQUIRE(brc_record_start(a.w, rec.c_str(), &rd) == BRC_OK);
  REQUIRE(brc_world_run_stage(a.w, INT64_MAX, nullptr) == BRC_OK);  // the compaction
  REQUIRE(brc_world_step(a.w, 150) == BRC_OK);                      // into the first loading stage
  const std::string mid = dir + "/mid.brc";
  REQUIRE(brc_world_save_checkpoint(a.w, mid.c_str()) == BRC_OK);
  const brc_oedometer_status at_mid = status_of(a.w);
  REQUIRE(at_mid.stage == 1);
  REQUIRE(at_mid.stage_steps == 150);
  REQUIRE(brc_world_step(a.w, INT64_MAX) == BRC_OK);
  REQUIRE(brc_record_stop(a.w) == BRC_OK);

  // A low-level handle becomes the oedometer world its checkpoint holds.
  brc_world_def wd;
  brc_world_def_default(&wd);
  Handle b;
  REQUIRE(brc_world_create(&wd, &b.w) == BRC_OK);
  brc_oedometer_status none;
  CHECK(brc_world_get_oedometer_status(b.w, &none) == BRC_STATE_ERROR);
  CHECK(last().find("not an oedometer world") != std::string::npos);
  REQUIRE(brc_world_load_checkpoint(b.w, mid.c_str()) == BRC_OK);
  const brc_oedometer_status loaded = status_of(b.w);
  CHECK(loaded.stage == 1);
  CHECK(loaded.stage_steps == 150);
  CHECK(stages_of(b.w).size() == 1);  // the compaction's record came with it
  REQUIRE(brc_world_step(b.w, INT64_MAX) == BRC_OK);
  CHECK(hash_of(b.w) == hash_of(a.w));
  const auto sa = stages_of(a.w), sb = stages_of(b.w);
  REQUIRE(sa.size() == sb.size());
  for (std::size_t k = 0; k < sa.size(); ++k) {
    CHECK(sa[k].void_ratio == sb[k].void_ratio);
    CHECK(sa[k].sigma_v == sb[k].sigma_v);
  }

  brc_replay_result res;
  CHECK(brc_replay(rec.c_str(), 0, &res) == BRC_OK);
  INFO(last());
  CHECK(res.identical == 1);
  CHECK(res.end_step == status_of(a.w).step);
  CHECK(brc_replay(rec.c_str(), 1, &res) == BRC_OK);  // from its embedded checkpoint at step 1000
  CHECK(res.identical == 1);
}

TEST_CASE("bad oedometer defs and stresses are refused naming the field; scenarios of other kinds too") {
  Scn sc(kTiny);
  brc_world* w = reinterpret_cast<brc_world*>(1);
  brc_oedometer_def def;
  REQUIRE(brc_oedometer_def_default(&def) == BRC_OK);
  CHECK(def.series == 'B');
  CHECK(def.max_stage_steps == 100000);
  CHECK(brc_world_create_oedometer(sc.s, nullptr, nullptr, 0, 1, &w) == BRC_INVALID_ARGUMENT);
  CHECK(w == nullptr);
  CHECK(last().find("def is NULL") != std::string::npos);
  brc_oedometer_def raw{};
  CHECK(brc_world_create_oedometer(sc.s, &raw, nullptr, 0, 1, &w) == BRC_INVALID_ARGUMENT);
  CHECK(last().find("brc_oedometer_def_default") != std::string::npos);
  struct Bad {
    void (*edit)(brc_oedometer_def&);
    const char* field;
  };
  const Bad bad[] = {
      {[](brc_oedometer_def& d) { d.tolerance = std::nan(""); }, "def.tolerance"},
      {[](brc_oedometer_def& d) { d.tolerance = 0.6; }, "def.tolerance"},
      {[](brc_oedometer_def& d) { d.balance = 0.0; }, "def.balance"},
      {[](brc_oedometer_def& d) { d.unload_to = -1.0; }, "def.unload_to"},
      {[](brc_oedometer_def& d) { d.unload_to = 2e6; }, "def.unload_to"},  // not below the last stress
      {[](brc_oedometer_def& d) { d.min_stage_steps = -1; }, "def.min_stage_steps"},
      {[](brc_oedometer_def& d) {
         d.max_stage_steps = 10;
         d.min_stage_steps = 20;
       }, "def.max_stage_steps"},
      {[](brc_oedometer_def& d) { d.sieves = 3; }, "def.sieves"},
      {[](brc_oedometer_def& d) { d.series = 'Z'; }, "def.series"},
      {[](brc_oedometer_def& d) { d.seed_index = -1; }, "def.seed_index"},
  };
  const double ok[2] = {0.5e6, 1e6};
  for (const Bad& b : bad) {
    brc_oedometer_def d = def;
    b.edit(d);
    w = reinterpret_cast<brc_world*>(1);
    CHECK(brc_world_create_oedometer(sc.s, &d, ok, 2, 1, &w) == BRC_INVALID_ARGUMENT);
    CHECK(w == nullptr);
    INFO(last());
    CHECK(last().find(b.field) != std::string::npos);
  }
  struct BadList {
    std::vector<double> s;
    const char* what;
  };
  const BadList lists[] = {
      {{1e6, 1e6}, "stresses must rise: stresses[1]"},
      {{2e6, 1e6}, "stresses must rise: stresses[1]"},
      {{0.0, 1e6}, "stresses[0] must be in (0, 1e11] Pa"},
      {{0.5e6, std::nan("")}, "stresses[1] must be in"},
      {{1e6}, "stress_count must be in [2, 1000]"},
  };
  for (const BadList& l : lists) {
    w = reinterpret_cast<brc_world*>(1);
    CHECK(brc_world_create_oedometer(sc.s, &def, l.s.data(), static_cast<int32_t>(l.s.size()), 1, &w) ==
          BRC_INVALID_ARGUMENT);
    CHECK(w == nullptr);
    INFO(last());
    CHECK(last().find(l.what) != std::string::npos);
  }
  CHECK(brc_world_create_oedometer(sc.s, &def, nullptr, 2, 1, &w) == BRC_INVALID_ARGUMENT);
  CHECK(last().find("stresses is NULL") != std::string::npos);
  CHECK(brc_world_create_oedometer(sc.s, &def, ok, 2, 0, &w) == BRC_INVALID_ARGUMENT);
  CHECK(brc_world_create_oedometer(nullptr, &def, ok, 2, 1, &w) == BRC_INVALID_HANDLE);
  CHECK(brc_world_create_oedometer_abi(BRC_ABI_VERSION + 1, sc.s, &def, ok, 2, 1, &w) == BRC_INVALID_ARGUMENT);
  CHECK(brc_scenario_get_oedometer_def(sc.s, 1, &def) == BRC_OUT_OF_RANGE);

  // An oedometer scenario has no biaxial tests; the paper's none of its defs,
  // and its series, whose box is flexible-free but whose list must be given.
  CHECK(brc_world_create_test(sc.s, 0, 1, &w) == BRC_STATE_ERROR);
  CHECK(last().find("brc_world_create_oedometer") != std::string::npos);
  CHECK(brc_scenario_get_test(sc.s, 0, nullptr, nullptr) == BRC_STATE_ERROR);
  brc_scenario* paper = nullptr;
  REQUIRE(brc_scenario_paper(1, &paper) == BRC_OK);
  CHECK(brc_scenario_get_oedometer_def(paper, 0, &def) == BRC_STATE_ERROR);
  CHECK(last().find("not an oedometer scenario") != std::string::npos);
  int32_t n = 0;
  CHECK(brc_scenario_get_oedometer_stresses(paper, 0, nullptr, &n) == BRC_STATE_ERROR);
  brc_oedometer_def_default(&def);
  CHECK(brc_world_create_oedometer(paper, &def, nullptr, 0, 1, &w) == BRC_INVALID_ARGUMENT);
  CHECK(last().find("not an oedometer one") != std::string::npos);
  brc_scenario_destroy(paper);

  Handle h;
  h.w = unit_world(sc.s, 0);
  brc_protocol_status ps;
  CHECK(brc_world_get_protocol_status(h.w, &ps) == BRC_STATE_ERROR);
  CHECK(last().find("brc_world_get_oedometer_status") != std::string::npos);
  brc_sample sample;
  CHECK(brc_world_get_sample(h.w, &sample) == BRC_STATE_ERROR);
  CHECK(brc_world_get_oedometer_status(h.w, nullptr) == BRC_INVALID_ARGUMENT);
  CHECK(brc_world_get_oedometer_stages(h.w, -1, nullptr, &n) == BRC_INVALID_ARGUMENT);
  CHECK(brc_world_get_oedometer_stages(h.w, 0, nullptr, nullptr) == BRC_INVALID_ARGUMENT);
  int32_t size = 0;
  for (const char* s : {"brc_oedometer_def", "brc_oedometer_status", "brc_oedometer_stage"}) {
    CHECK(brc_struct_size(s, &size) == BRC_OK);
    CHECK(size > 0);
  }
  CHECK(brc_struct_size("brc_oedometer_def", &size) == BRC_OK);
  CHECK(size == static_cast<int32_t>(sizeof(brc_oedometer_def)));
}

TEST_CASE("an oedometer blob that does not fit its world, or is cut short, changes nothing") {
  Scn sc(kTiny);
  Handle h;
  h.w = unit_world(sc.s, 0);
  REQUIRE(brc_world_step(h.w, 20) == BRC_OK);
  const std::string before = hash_of(h.w);
  int64_t size = 0;
  REQUIRE(brc_world_save_checkpoint_buffer(h.w, nullptr, 0, &size) == BRC_OK);
  std::vector<std::uint8_t> image(static_cast<std::size_t>(size));
  REQUIRE(brc_world_save_checkpoint_buffer(h.w, image.data(), size, &size) == BRC_OK);
  LoadedCheckpoint lc = decode_checkpoint(image);
  REQUIRE(lc.protocol_blob.compare(0, 4, "OEDO") == 0);

  World no_walls = lc.world;
  no_walls.walls.clear();
  no_walls.wall_contacts.clear();
  const std::vector<std::uint8_t> bad = encode_checkpoint(no_walls, lc.protocol_blob);
  CHECK(brc_world_load_checkpoint_buffer(h.w, bad.data(), static_cast<int64_t>(bad.size())) == BRC_FILE_ERROR);
  INFO(last());
  CHECK(last().find("oedometer blob: oedometer state: an oedometer needs its four walls") != std::string::npos);
  const std::vector<std::uint8_t> cut = encode_checkpoint(lc.world, lc.protocol_blob.substr(0, 12));
  CHECK(brc_world_load_checkpoint_buffer(h.w, cut.data(), static_cast<int64_t>(cut.size())) == BRC_FILE_ERROR);
  CHECK(last().find("oedometer") != std::string::npos);
  CHECK(hash_of(h.w) == before);
  CHECK(status_of(h.w).stage_steps == 20);
  REQUIRE(brc_world_step(h.w, 1) == BRC_OK);  // still an oedometer world, stepping
  CHECK(status_of(h.w).stage_steps == 21);
}
