// Single-grain crushing through the C API: a grain made from a crush
// scenario's def is the CLI's grain (the same state hash, curve.csv's
// points); its status, curve and fragments; its checkpoint loads into any
// handle and finishes with the same bits; its run record replays; bad
// defs, series that cannot crush and checkpoints it cannot drive are refused,
// naming what is wrong and changing nothing.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "breccia/breccia.h"
#include "app/crush_plan.hpp"
#include "app/crush_run.hpp"
#include "app/scenario.hpp"
#include "format/checkpoint.hpp"
#include "format/crush_blob.hpp"
#include "format/state_hash.hpp"
#include "test_dir.hpp"

using namespace breccia;

namespace {

std::string last() { return brc_last_error_message(); }

const char* kTiny = R"(name = "tiny-crush"
test = "crush"
[crush]
diameters_m = [0.05, 0.1]
grains = 3
[material]
kn = 2.0e8
ks = 2.0e8
[generation]
seed = 4
[series.B]
subparticles = [6, 6]
lambda = 1.0
sigma_t_mpa = 3.5
sigma_c_mpa = 35.0
cohesion_mpa = 7.5
weibull_modulus = 5.0
weibull_reference_diameter_m = 0.05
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

brc_crush_status status_of(const brc_world* w) {
  brc_crush_status s;
  REQUIRE(brc_world_get_crush_status(w, &s) == BRC_OK);
  return s;
}

struct Curve {
  std::vector<double> u, f;
};
Curve curve_of(const brc_world* w) {
  int32_t n = 0;
  REQUIRE(brc_world_get_crush_curve(w, 0, nullptr, nullptr, &n) == BRC_OK);
  Curve c{std::vector<double>(static_cast<std::size_t>(n)), std::vector<double>(static_cast<std::size_t>(n))};
  REQUIRE(brc_world_get_crush_curve(w, n, c.u.data(), c.f.data(), &n) == BRC_OK);
  return c;
}

// curve.csv's displacement and force columns.
Curve read_curve_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  Curve c;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    c.u.push_back(v.at(2));
    c.f.push_back(v.at(4));
  }
  return c;
}

}  // namespace

TEST_CASE("a crush scenario's grain through the C API is the CLI's: hash, curve, peak, sigma = F / d") {
  Scn sc(kTiny);
  brc_scenario_info info;
  REQUIRE(brc_scenario_get_info(sc.s, &info) == BRC_OK);
  CHECK(info.tests == 6);  // 2 sizes x 3 grains
  brc_crush_def def;
  REQUIRE(brc_scenario_get_crush_def(sc.s, 4, &def) == BRC_OK);  // size 1, grain 1
  CHECK(def.size_index == 1);
  CHECK(def.grain_index == 1);
  CHECK(def.diameter == 0.1);
  CHECK(def.series == 'B');
  Handle h;
  REQUIRE(brc_world_create_crush(sc.s, &def, 1, &h.w) == BRC_OK);
  int64_t steps = 0;
  REQUIRE(brc_world_run_stage(h.w, INT64_MAX, &steps) == BRC_OK);
  const brc_crush_status st = status_of(h.w);
  REQUIRE(st.done == 1);
  CHECK(st.steps == steps);
  CHECK(st.end_reason != BRC_CRUSH_END_NONE);
  CHECK(st.peak_stress == st.peak_force / st.diameter);  // sigma = F / d
  CHECK(st.first_break_step >= 0);
  CHECK(st.breaks_tension + st.breaks_compression + st.breaks_shear >= 1);
  CHECK(brc_world_run_stage(h.w, 10, &steps) == BRC_OK);  // a finished crush does not move
  CHECK(steps == 0);

  // The CLI's run of the same unit.
  const Scenario parsed = parse_scenario(kTiny, "tiny.toml");
  const std::string dir = fresh_test_dir("capi_crush", "cli");
  const TestResult r = run_crush_test(crush_test_spec(parsed, 1, 1), dir, 1, 0, {});
  CHECK(hash_of(h.w) == r.state_hash);
  CHECK(st.peak_force == r.peak_force);
  const Curve c = curve_of(h.w), csv = read_curve_csv(dir + "/curve.csv");
  REQUIRE(c.f.size() == csv.f.size());
  for (std::size_t k = 0; k < c.f.size(); ++k) {
    CHECK(c.u[k] == doctest::Approx(csv.u[k]).epsilon(1e-8));
    CHECK(c.f[k] == doctest::Approx(csv.f[k]).epsilon(1e-8).scale(1e-3 * st.peak_force));
  }
  // The peak is tracked every step, the curve sampled: its largest point is
  // the peak or just below it.
  const double fmax = *std::max_element(c.f.begin(), c.f.end());
  CHECK(fmax <= st.peak_force);
  CHECK(fmax >= 0.98 * st.peak_force);
  CHECK(c.u.back() == st.displacement);

  // Fragments: their areas make up the grain, their count the status's.
  int32_t n = 0;
  REQUIRE(brc_world_get_fragment_sizes(h.w, 0, nullptr, nullptr, &n) == BRC_OK);
  CHECK(n == st.fragments);
  std::vector<double> area(static_cast<std::size_t>(n)), d(static_cast<std::size_t>(n));
  REQUIRE(brc_world_get_fragment_sizes(h.w, n, area.data(), d.data(), &n) == BRC_OK);
  double total = 0.0;
  for (std::size_t k = 0; k < area.size(); ++k) {
    total += area[k];
    CHECK(d[k] == doctest::Approx(std::sqrt(4.0 * area[k] / std::numbers::pi)));
  }
  CHECK(std::sqrt(4.0 * total / std::numbers::pi) == doctest::Approx(0.1).epsilon(1e-9));
  CHECK(brc_world_get_fragment_sizes(h.w, n - 1, area.data(), nullptr, &n) == BRC_BUFFER_TOO_SMALL);
}

TEST_CASE("a crush checkpoint loads into any handle and finishes with the same bits; its record replays") {
  Scn sc(kTiny);
  brc_crush_def def;
  REQUIRE(brc_scenario_get_crush_def(sc.s, 0, &def) == BRC_OK);
  Handle a;
  REQUIRE(brc_world_create_crush(sc.s, &def, 1, &a.w) == BRC_OK);
  const std::string dir = fresh_test_dir("capi_crush", "restart");
  const std::string rec = dir + "/crush.brr";
  brc_record_def rd;
  brc_record_def_default(&rd);
  rd.hash_every = 50;
  rd.checkpoint_every = 400;
  REQUIRE(brc_record_start(a.w, rec.c_str(), &rd) == BRC_OK);
  REQUIRE(brc_world_step(a.w, 300) == BRC_OK);
  const std::string mid = dir + "/mid.brc";
  REQUIRE(brc_world_save_checkpoint(a.w, mid.c_str()) == BRC_OK);
  const brc_crush_status at_mid = status_of(a.w);
  REQUIRE(at_mid.done == 0);
  REQUIRE(brc_world_run_stage(a.w, INT64_MAX, nullptr) == BRC_OK);
  REQUIRE(brc_record_stop(a.w) == BRC_OK);
  const brc_crush_status end = status_of(a.w);

  // A low-level handle becomes the crush world its checkpoint holds.
  brc_world_def wd;
  brc_world_def_default(&wd);
  Handle b;
  REQUIRE(brc_world_create(&wd, &b.w) == BRC_OK);
  brc_crush_status none;
  CHECK(brc_world_get_crush_status(b.w, &none) == BRC_STATE_ERROR);
  CHECK(last().find("not a crush world") != std::string::npos);
  REQUIRE(brc_world_load_checkpoint(b.w, mid.c_str()) == BRC_OK);
  const brc_crush_status loaded = status_of(b.w);
  CHECK(loaded.steps == at_mid.steps);
  CHECK(loaded.peak_force == at_mid.peak_force);
  CHECK(curve_of(b.w).f.empty());  // a loaded checkpoint starts a new curve
  REQUIRE(brc_world_run_stage(b.w, INT64_MAX, nullptr) == BRC_OK);
  CHECK(hash_of(b.w) == hash_of(a.w));
  const brc_crush_status again = status_of(b.w);
  CHECK(again.peak_force == end.peak_force);
  CHECK(again.end_reason == end.end_reason);
  CHECK(again.steps == end.steps);
  // Its curve is the tail of the first handle's, point for point.
  const Curve ca = curve_of(a.w), cb = curve_of(b.w);
  REQUIRE(cb.f.size() <= ca.f.size());
  CHECK(std::equal(cb.f.begin(), cb.f.end(), ca.f.end() - static_cast<std::ptrdiff_t>(cb.f.size())));

  brc_replay_result res;
  CHECK(brc_replay(rec.c_str(), 0, &res) == BRC_OK);
  INFO(last());
  CHECK(res.identical == 1);
  CHECK(res.end_step == end.steps);
  CHECK(brc_replay(rec.c_str(), 1, &res) == BRC_OK);  // from its embedded checkpoint at step 400
  CHECK(res.identical == 1);
}

TEST_CASE("bad crush defs and series that cannot crush are refused naming the field") {
  Scn sc(kTiny);
  brc_world* w = reinterpret_cast<brc_world*>(1);
  brc_crush_def def;
  REQUIRE(brc_crush_def_default(&def) == BRC_OK);
  CHECK(def.diameter == 0.2);
  CHECK(def.force_drop == 0.3);
  CHECK(brc_world_create_crush(sc.s, nullptr, 1, &w) == BRC_INVALID_ARGUMENT);
  CHECK(w == nullptr);
  CHECK(last().find("def is NULL") != std::string::npos);
  brc_crush_def raw{};
  CHECK(brc_world_create_crush(sc.s, &raw, 1, &w) == BRC_INVALID_ARGUMENT);
  CHECK(last().find("brc_crush_def_default") != std::string::npos);
  struct Bad {
    void (*edit)(brc_crush_def&);
    const char* field;
  };
  const Bad bad[] = {
      {[](brc_crush_def& d) { d.diameter = std::nan(""); }, "def.diameter"},
      {[](brc_crush_def& d) { d.diameter = 2e3; }, "def.diameter"},
      {[](brc_crush_def& d) { d.force_drop = 1.0; }, "def.force_drop"},
      {[](brc_crush_def& d) { d.platen_speed = -1.0; }, "def.platen_speed"},
      {[](brc_crush_def& d) { d.dt_fraction = INFINITY; }, "def.dt_fraction"},
      {[](brc_crush_def& d) { d.sample_every = -1; }, "def.sample_every"},
      {[](brc_crush_def& d) { d.grain_index = -1; }, "def.grain_index"},
      {[](brc_crush_def& d) { d.random_orientation = 2; }, "def.random_orientation"},
      {[](brc_crush_def& d) { d.series = 'Z'; }, "def.series"},
      {[](brc_crush_def& d) { d.series = 'A'; }, "breakage must be on"},
      {[](brc_crush_def& d) { d.series = 'I'; }, "never break"},
  };
  for (const Bad& b : bad) {
    brc_crush_def d = def;
    b.edit(d);
    w = reinterpret_cast<brc_world*>(1);
    CHECK(brc_world_create_crush(sc.s, &d, 1, &w) == BRC_INVALID_ARGUMENT);
    CHECK(w == nullptr);
    INFO(last());
    CHECK(last().find(b.field) != std::string::npos);
  }
  CHECK(brc_world_create_crush(sc.s, &def, 0, &w) == BRC_INVALID_ARGUMENT);
  CHECK(brc_world_create_crush(nullptr, &def, 1, &w) == BRC_INVALID_HANDLE);
  CHECK(brc_world_create_crush_abi(BRC_ABI_VERSION + 1, sc.s, &def, 1, &w) == BRC_INVALID_ARGUMENT);
  CHECK(brc_scenario_get_crush_def(sc.s, 6, &def) == BRC_OUT_OF_RANGE);

  // A crush scenario has no biaxial tests; a biaxial one no crush defs, and a
  // crush world no biaxial status.
  CHECK(brc_world_create_test(sc.s, 0, 1, &w) == BRC_STATE_ERROR);
  CHECK(last().find("brc_world_create_crush") != std::string::npos);
  brc_scenario* paper = nullptr;
  REQUIRE(brc_scenario_paper(1, &paper) == BRC_OK);
  CHECK(brc_scenario_get_crush_def(paper, 0, &def) == BRC_STATE_ERROR);
  CHECK(last().find("not a crush scenario") != std::string::npos);
  brc_scenario_destroy(paper);
  Handle h;
  brc_crush_def_default(&def);
  def.diameter = 0.05;
  REQUIRE(brc_world_create_crush(sc.s, &def, 1, &h.w) == BRC_OK);
  brc_protocol_status ps;
  CHECK(brc_world_get_protocol_status(h.w, &ps) == BRC_STATE_ERROR);
  CHECK(last().find("brc_world_get_crush_status") != std::string::npos);
  brc_sample sample;
  CHECK(brc_world_get_sample(h.w, &sample) == BRC_STATE_ERROR);
  CHECK(brc_world_get_crush_status(h.w, nullptr) == BRC_INVALID_ARGUMENT);
  int32_t n = 0;
  CHECK(brc_world_get_crush_curve(h.w, -1, nullptr, nullptr, &n) == BRC_INVALID_ARGUMENT);
  CHECK(brc_world_get_crush_curve(h.w, 0, nullptr, nullptr, nullptr) == BRC_INVALID_ARGUMENT);
  int32_t size = 0;
  CHECK(brc_struct_size("brc_crush_def", &size) == BRC_OK);
  CHECK(size == static_cast<int32_t>(sizeof(brc_crush_def)));
  CHECK(brc_struct_size("brc_nothing", &size) == BRC_OUT_OF_RANGE);
}

TEST_CASE("a checkpoint of a test the C API cannot drive, or a crush blob that does not fit, changes nothing") {
  Scn sc(kTiny);
  brc_crush_def def;
  brc_crush_def_default(&def);
  def.diameter = 0.05;
  Handle h;
  REQUIRE(brc_world_create_crush(sc.s, &def, 1, &h.w) == BRC_OK);
  REQUIRE(brc_world_step(h.w, 20) == BRC_OK);
  const std::string before = hash_of(h.w);
  int64_t size = 0;
  REQUIRE(brc_world_save_checkpoint_buffer(h.w, nullptr, 0, &size) == BRC_OK);
  std::vector<std::uint8_t> image(static_cast<std::size_t>(size));
  REQUIRE(brc_world_save_checkpoint_buffer(h.w, image.data(), size, &size) == BRC_OK);
  LoadedCheckpoint lc = decode_checkpoint(image);

  // Another test's state (a tag this library does not drive).
  const std::vector<std::uint8_t> other = encode_checkpoint(lc.world, "SHAK\x01\x02");
  CHECK(brc_world_load_checkpoint_buffer(h.w, other.data(), static_cast<int64_t>(other.size())) == BRC_FILE_ERROR);
  CHECK(last().find("'SHAK'") != std::string::npos);
  // A crush's blob with a world that has lost its platens.
  World no_platens = lc.world;
  no_platens.walls.clear();
  no_platens.wall_contacts.clear();
  const std::vector<std::uint8_t> bad = encode_checkpoint(no_platens, lc.protocol_blob);
  CHECK(brc_world_load_checkpoint_buffer(h.w, bad.data(), static_cast<int64_t>(bad.size())) == BRC_FILE_ERROR);
  INFO(last());
  CHECK(last().find("crush blob: crush state: a crush needs its two platens") != std::string::npos);
  // A crush blob cut short.
  const std::vector<std::uint8_t> cut = encode_checkpoint(lc.world, lc.protocol_blob.substr(0, 12));
  CHECK(brc_world_load_checkpoint_buffer(h.w, cut.data(), static_cast<int64_t>(cut.size())) == BRC_FILE_ERROR);
  CHECK(last().find("crush blob") != std::string::npos);
  CHECK(hash_of(h.w) == before);
  CHECK(status_of(h.w).steps == 20);
  REQUIRE(brc_world_step(h.w, 1) == BRC_OK);  // still a crush world, stepping
  CHECK(status_of(h.w).steps == 21);
}
