// One journal for the CLI and the C API: a record written by `breccia run
// --record` (a flexible-boundary test) replays bit-identically through
// brc_replay; records written through the C API (a plain world with
// brc_world_set_velocities, a protocol world with its stage change) replay
// bit-identically through `breccia replay`; a call nobody registered is
// named by both.
#include <doctest/doctest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "breccia/breccia.h"
#include "format/record.hpp"
#include "sample_world.hpp"
#include "test_dir.hpp"

namespace fs = std::filesystem;

namespace {

std::string dir_for(const char* name) {
  return fresh_test_dir("journal_cross", name);
}

struct Cli {
  int status = -1;
  std::string out;
};

/// Runs the CLI, capturing stdout and stderr.
Cli cli(const std::string& args) {
  Cli r;
  const std::string cmd = std::string(BRECCIA_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// A small breakage test (examples/small.toml as it was when this hash was
/// taken, kept here so that the example may change) with the paper's
/// flexible boundary.
std::string flexible_scenario() {
  return R"(name = "small"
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
[boundary]
kind = "flexible"
)";
}

struct World {
  brc_world* w = nullptr;
  ~World() {
    if (w) brc_world_destroy(w);
  }
};

}  // namespace

TEST_CASE("a flexible test recorded by `breccia run --record` replays bit-identically through brc_replay") {
  const std::string dir = dir_for("cli");
  {
    std::ofstream(dir + "/flex.toml") << flexible_scenario();
  }
  const Cli run = cli("run " + dir + "/flex.toml --out " + dir + "/out --threads 1 --jobs 1 --record " + dir +
                      "/flex.brr");
  INFO(run.out);
  REQUIRE(run.status == 0);
  // Recording changes nothing: the state hash of this run without --record
  // (9e720dedfd61aef1 before the loads of a replaced perimeter faded out,
  // d73eed82d6ab0b50 before the flexible tests got their platens in
  // compaction: deliberate changes of the physics, docs/validation.md).
  CHECK(run.out.find("state_hash=743b75753ded05d7") != std::string::npos);
  brc_replay_result res;
  CHECK(brc_replay((dir + "/flex.brr").c_str(), 0, &res) == BRC_OK);
  INFO(res.summary << " " << brc_last_error_message());
  CHECK(res.identical == 1);
  CHECK(res.hashes_checked > 100);
  CHECK(res.calls_applied >= 3);  // the boundary at the start, the stage change, and after each checkpoint
  // From an embedded checkpoint: the boundary journalled after it restores the perimeter.
  CHECK(brc_replay((dir + "/flex.brr").c_str(), 1, &res) == BRC_OK);
  CHECK(res.identical == 1);
  // And through the CLI as well.
  const Cli rep = cli("replay " + dir + "/flex.brr");
  INFO(rep.out);
  CHECK(rep.status == 0);
  CHECK(rep.out.find("bit-identical") != std::string::npos);
}

TEST_CASE("a world destroyed while recording closes its record with the final state's hash") {
  const std::string path = dir_for("destroyed") + "/r.brr";
  brc_record_def rd;
  REQUIRE(brc_record_def_default(&rd) == BRC_OK);
  rd.hash_every = 50;
  brc_world_def def;
  REQUIRE(brc_world_def_default(&def) == BRC_OK);
  def.config.dt = 1e-5;
  brc_world* w = nullptr;
  REQUIRE(brc_world_create(&def, &w) == BRC_OK);
  REQUIRE(brc_record_start(w, path.c_str(), &rd) == BRC_OK);
  brc_material_def m;
  brc_material_def_default(&m);
  int32_t mat = -1, id = -1;
  REQUIRE(brc_world_add_material(w, &m, &mat) == BRC_OK);
  REQUIRE(brc_world_add_box_walls(w, 0.0, 0.0, 1.0, 1.0, mat, &id) == BRC_OK);
  const double sq[8] = {0.4, 0.1, 0.5, 0.1, 0.5, 0.2, 0.4, 0.2};
  REQUIRE(brc_world_add_polygon(w, sq, 4, mat, &id) == BRC_OK);
  REQUIRE(brc_world_step(w, 100) == BRC_OK);
  const double vx[1] = {0.5};
  REQUIRE(brc_world_set_velocities(w, 0, 1, vx, nullptr, nullptr) == BRC_OK);  // after the last hash (step 100)
  REQUIRE(brc_world_step(w, 20) == BRC_OK);
  REQUIRE(brc_world_destroy(w) == BRC_OK);  // no brc_record_stop
  const breccia::RecordReader rec(path);
  CHECK(rec.complete());
  CHECK(rec.has_final_hash());
  CHECK(rec.chunks().back().step == 120);
  const Cli rep = cli("replay " + path);
  INFO(rep.out);
  CHECK(rep.status == 0);
  CHECK(rep.out.find("bit-identical (3 hashes checked)") != std::string::npos);
}

TEST_CASE("records written through the C API replay bit-identically through `breccia replay`") {
  const std::string dir = dir_for("capi");
  brc_record_def rd;
  REQUIRE(brc_record_def_default(&rd) == BRC_OK);
  rd.hash_every = 50;
  rd.checkpoint_every = 1000;

  SUBCASE("a plain world with brc_world_set_velocities") {
    brc_world_def def;
    REQUIRE(brc_world_def_default(&def) == BRC_OK);
    def.config.dt = 1e-5;
    World h;
    REQUIRE(brc_world_create(&def, &h.w) == BRC_OK);
    const std::string path = dir + "/plain.brr";
    REQUIRE(brc_record_start(h.w, path.c_str(), &rd) == BRC_OK);
    brc_material_def m;
    brc_material_def_default(&m);
    int32_t mat = -1, id = -1;
    REQUIRE(brc_world_add_material(h.w, &m, &mat) == BRC_OK);
    REQUIRE(brc_world_add_box_walls(h.w, 0.0, 0.0, 1.0, 1.0, mat, &id) == BRC_OK);
    for (int k = 0; k < 4; ++k) {
      const double x = 0.1 + 0.2 * k, y = 0.1 + 0.05 * k;
      const double sq[8] = {x, y, x + 0.1, y, x + 0.1, y + 0.1, x, y + 0.1};
      REQUIRE(brc_world_add_polygon(h.w, sq, 4, mat, &id) == BRC_OK);
    }
    REQUIRE(brc_world_step(h.w, 300) == BRC_OK);
    const double vx[2] = {0.5, -0.25}, omega[2] = {1.0, 0.0};
    REQUIRE(brc_world_set_velocities(h.w, 1, 2, vx, nullptr, omega) == BRC_OK);
    REQUIRE(brc_world_step(h.w, 700) == BRC_OK);
    REQUIRE(brc_record_stop(h.w) == BRC_OK);
    const Cli rep = cli("replay " + path);
    INFO(rep.out);
    CHECK(rep.status == 0);
    CHECK(rep.out.find("bit-identical") != std::string::npos);
  }

  SUBCASE("a protocol world (flexible boundary) through its stage change, with brc_world_set_velocities") {
    brc_scenario* sc = nullptr;
    REQUIRE(brc_scenario_load_string(flexible_scenario().c_str(), &sc) == BRC_OK);
    World h;
    REQUIRE(brc_world_create_test(sc, 0, 1, &h.w) == BRC_OK);
    brc_scenario_destroy(sc);
    const std::string path = dir + "/protocol.brr";
    REQUIRE(brc_record_start(h.w, path.c_str(), &rd) == BRC_OK);
    REQUIRE(brc_world_step(h.w, 120) == BRC_OK);
    const double vy[1] = {-0.01};
    REQUIRE(brc_world_set_velocities(h.w, 3, 1, nullptr, vy, nullptr) == BRC_OK);
    int64_t n = 0;
    REQUIRE(brc_world_run_stage(h.w, 100000, &n) == BRC_OK);  // to the end of compaction
    CHECK(n > 0);
    REQUIRE(brc_world_step(h.w, 1500) == BRC_OK);  // into shearing
    brc_protocol_status ps;
    REQUIRE(brc_world_get_protocol_status(h.w, &ps) == BRC_OK);
    CHECK(ps.stage != 0);
    REQUIRE(brc_record_stop(h.w) == BRC_OK);
    const Cli rep = cli("replay " + path);
    INFO(rep.out);
    CHECK(rep.status == 0);
    CHECK(rep.out.find("bit-identical") != std::string::npos);
    const Cli mid = cli("replay " + path + " --from-checkpoint 2");
    INFO(mid.out);
    CHECK(mid.status == 0);
    // brc_replay reads it too.
    brc_replay_result res;
    CHECK(brc_replay(path.c_str(), 0, &res) == BRC_OK);
    CHECK(res.identical == 1);
  }
}

TEST_CASE("a recorded world that loads a protocol checkpoint replays as the protocol world it became") {
  const std::string dir = dir_for("load_protocol");
  brc_scenario* sc = nullptr;
  REQUIRE(brc_scenario_load_string(flexible_scenario().c_str(), &sc) == BRC_OK);
  World t;
  REQUIRE(brc_world_create_test(sc, 0, 1, &t.w) == BRC_OK);
  brc_scenario_destroy(sc);
  REQUIRE(brc_world_step(t.w, 150) == BRC_OK);
  int64_t size = 0;
  REQUIRE(brc_world_save_checkpoint_buffer(t.w, nullptr, 0, &size) == BRC_OK);
  std::vector<uint8_t> image(static_cast<std::size_t>(size));
  REQUIRE(brc_world_save_checkpoint_buffer(t.w, image.data(), size, &size) == BRC_OK);

  brc_world_def def;
  REQUIRE(brc_world_def_default(&def) == BRC_OK);
  World p;
  REQUIRE(brc_world_create(&def, &p.w) == BRC_OK);
  brc_record_def rd;
  REQUIRE(brc_record_def_default(&rd) == BRC_OK);
  rd.hash_every = 25;
  const std::string path = dir + "/loaded.brr";
  REQUIRE(brc_record_start(p.w, path.c_str(), &rd) == BRC_OK);
  REQUIRE(brc_world_load_checkpoint_buffer(p.w, image.data(), size) == BRC_OK);  // a protocol world now
  REQUIRE(brc_world_step(p.w, 300) == BRC_OK);
  REQUIRE(brc_record_stop(p.w) == BRC_OK);
  const Cli rep = cli("replay " + path);
  INFO(rep.out);
  CHECK(rep.status == 0);
  CHECK(rep.out.find("bit-identical") != std::string::npos);
}

TEST_CASE("a record with a call nobody registered: both replays name it") {
  const std::string dir = dir_for("unknown");
  const std::string path = dir + "/unknown.brr";
  {
    breccia::World w = breccia::make_sample_world({.polygons = 3});
    breccia::RecordWriter rec(path, w, 5, 0);
    breccia::step_world(w, 5);
    rec.after_step(w);
    rec.record_call("brc_world_teleport", "");
    breccia::step_world(w, 5);
    rec.after_step(w);
  }
  brc_replay_result res;
  CHECK(brc_replay(path.c_str(), 0, &res) == BRC_FILE_ERROR);
  const std::string msg = brc_last_error_message();
  CHECK(msg.find("unknown call \"brc_world_teleport\" at step 5") != std::string::npos);
  CHECK(msg.find("brc_world_set_velocities") != std::string::npos);  // it lists what it knows
  const Cli rep = cli("replay " + path);
  CHECK(rep.status == 2);
  CHECK(rep.out.find("unknown call \"brc_world_teleport\" at step 5") != std::string::npos);
}
