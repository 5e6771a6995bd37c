// The C API under faults: absurd inputs are refused at creation with the
// reason; a step that diverges marks the world failed (readable, but not
// stepped, saved or recorded until a checkpoint replaces it).
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "breccia/breccia.h"
#include "format/checkpoint.hpp"

namespace {

std::string last() { return brc_last_error_message(); }

struct Handle {
  brc_world* w = nullptr;
  ~Handle() {
    if (w) brc_world_destroy(w);
  }
};

const double kSquare[8] = {0.0, 0.0, 0.1, 0.0, 0.1, 0.1, 0.0, 0.1};

}  // namespace

TEST_CASE("absurd inputs are refused at creation, naming the value") {
  brc_world_def def;
  REQUIRE(brc_world_def_default(&def) == BRC_OK);
  Handle h;
  def.config.gravity_y = 1e308;
  CHECK(brc_world_create(&def, &h.w) == BRC_INVALID_ARGUMENT);
  CHECK(last().find("gravity_y") != std::string::npos);
  def.config.gravity_y = -2e6;
  CHECK(brc_world_create(&def, &h.w) == BRC_INVALID_ARGUMENT);
  CHECK(last().find("gravity (m/s^2) must have magnitude <= 1e6") != std::string::npos);
  def.config.gravity_y = -9.81;
  def.config.dt = 1e300;
  CHECK(brc_world_create(&def, &h.w) == BRC_INVALID_ARGUMENT);
  CHECK(last().find("config.dt") != std::string::npos);
  def.config.dt = 5e-321;
  CHECK(brc_world_create(&def, &h.w) == BRC_INVALID_ARGUMENT);
  CHECK(last().find("config.dt = 4.99") != std::string::npos);
  CHECK(last().find("e-321 s is outside the accepted range [1e-12, 1] s") !=
        std::string::npos);  // dt's one range, as the scenario and checkpoint say it
  def.config.dt = 1e-5;
  REQUIRE(brc_world_create(&def, &h.w) == BRC_OK);

  brc_material_def m;
  brc_material_def_default(&m);
  int32_t id = -1;
  m.density = 1e-320;
  CHECK(brc_world_add_material(h.w, &m, &id) == BRC_INVALID_ARGUMENT);
  CHECK(last().find("def.density") != std::string::npos);
  brc_material_def_default(&m);
  REQUIRE(brc_world_add_material(h.w, &m, &id) == BRC_OK);
  // A triangle of area 5e-321 m^2: its mass would be subnormal, 1/mass infinite.
  const double tiny[6] = {0.0, 0.0, 1e-160, 0.0, 0.0, 1e-160};
  CHECK(brc_world_add_polygon(h.w, tiny, 3, 0, &id) == BRC_INVALID_ARGUMENT);
  CHECK(last().find("outside the range of ordinary doubles") != std::string::npos);
  // A triangle at 1e200 m: refused for its position, not as "collinear".
  const double far[6] = {1e200, 0.0, 1e200 + 1e190, 0.0, 1e200, 1e190};
  CHECK(brc_world_add_polygon(h.w, far, 3, 0, &id) == BRC_INVALID_ARGUMENT);
  CHECK(last().find("out of range (|coordinate| > 1e15 m)") != std::string::npos);
  brc_counts c;
  REQUIRE(brc_world_get_counts(h.w, &c) == BRC_OK);
  CHECK(c.bodies == 0);  // nothing was added by the refused calls
}

TEST_CASE("scenario files: a directory or a device is a file error, refused unread") {
  brc_scenario* s = nullptr;
  CHECK(brc_scenario_load_file("/tmp", &s) == BRC_FILE_ERROR);
  CHECK(last().find("not a regular file") != std::string::npos);
  CHECK(brc_scenario_load_file("/dev/zero", &s) == BRC_FILE_ERROR);  // used to read forever
  CHECK(s == nullptr);
}

TEST_CASE("overlapping explicit parts of a base particle are refused; parts sharing edges are not") {
  brc_world_def def;
  brc_world_def_default(&def);
  Handle h;
  REQUIRE(brc_world_create(&def, &h.w) == BRC_OK);
  brc_material_def m;
  brc_material_def_default(&m);
  brc_bond_strength_def s;
  brc_bond_strength_def_default(&s);
  int32_t id, first, n;
  REQUIRE(brc_world_add_material(h.w, &m, &id) == BRC_OK);
  REQUIRE(brc_world_add_bond_strength(h.w, &s, &id) == BRC_OK);
  brc_base_particle_def b;
  brc_base_particle_def_default(&b);
  // Two halves of a 0.2 x 0.1 rectangle, then the second shifted 0.05 into the first.
  const double halves[16] = {0, 0, 0.1, 0, 0.1, 0.1, 0, 0.1, 0.1, 0, 0.2, 0, 0.2, 0.1, 0.1, 0.1};
  const double overlapping[16] = {0, 0, 0.1, 0, 0.1, 0.1, 0, 0.1, 0.05, 0, 0.15, 0, 0.15, 0.1, 0.05, 0.1};
  const int32_t off[3] = {0, 4, 8};
  CHECK(brc_world_add_base_particle_parts(h.w, overlapping, off, 2, &b, &first, &n) == BRC_INVALID_ARGUMENT);
  CHECK(last().find("parts 0 and 1 overlap") != std::string::npos);
  CHECK(brc_world_add_base_particle_parts(h.w, halves, off, 2, &b, &first, &n) == BRC_OK);
  CHECK(n == 2);
}

TEST_CASE("a step that diverges marks the world failed: it can be read, not stepped or saved") {
  brc_world_def def;
  brc_world_def_default(&def);
  def.config.gravity_y = 0.0;
  def.config.dt = 1.0;
  def.refuse_unsafe_dt = 0;
  Handle h;
  REQUIRE(brc_world_create(&def, &h.w) == BRC_OK);
  brc_material_def m;
  brc_material_def_default(&m);
  int32_t id;
  REQUIRE(brc_world_add_material(h.w, &m, &id) == BRC_OK);
  REQUIRE(brc_world_add_polygon(h.w, kSquare, 4, 0, &id) == BRC_OK);
  REQUIRE(brc_world_step(h.w, 1) == BRC_OK);
  std::int64_t size = 0;
  REQUIRE(brc_world_save_checkpoint_buffer(h.w, nullptr, 0, &size) == BRC_OK);
  std::vector<std::uint8_t> good(static_cast<std::size_t>(size));
  REQUIRE(brc_world_save_checkpoint_buffer(h.w, good.data(), size, &size) == BRC_OK);
  // A valid, finite state one step from overflow (no C call accepts such
  // magnitudes; a checkpoint can hold them): 1.5e308 m moving at 1.5e308 m/s.
  breccia::LoadedCheckpoint lc = breccia::decode_checkpoint(good);
  lc.world.bodies.x[0] = 1.5e308;
  lc.world.bodies.vx[0] = 1.5e308;
  const std::vector<std::uint8_t> edge = breccia::encode_checkpoint(lc.world);
  REQUIRE(brc_world_load_checkpoint_buffer(h.w, edge.data(), static_cast<std::int64_t>(edge.size())) == BRC_OK);
  CHECK(brc_world_step(h.w, 3) == BRC_STATE_ERROR);
  CHECK(last().find("diverged") != std::string::npos);
  CHECK(last().find("marked failed") != std::string::npos);
  // Readable...
  brc_counts c;
  CHECK(brc_world_get_counts(h.w, &c) == BRC_OK);
  double x = 0.0;
  std::int32_t n = 0;
  CHECK(brc_world_get_bodies(h.w, 1, &x, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr,
                             &n) == BRC_OK);
  CHECK_FALSE(std::isfinite(x));
  // ...but not stepped, saved or recorded.
  CHECK(brc_world_step(h.w, 1) == BRC_STATE_ERROR);
  CHECK(last().find("cannot step: the world failed") != std::string::npos);
  CHECK(brc_world_save_checkpoint_buffer(h.w, nullptr, 0, &size) == BRC_STATE_ERROR);
  CHECK(brc_world_save_checkpoint(h.w, "never-written.brc") == BRC_STATE_ERROR);
  brc_record_def rd;
  brc_record_def_default(&rd);
  CHECK(brc_record_start(h.w, "never-written.brr", &rd) == BRC_STATE_ERROR);
  // Loading a checkpoint gives a usable world again.
  REQUIRE(brc_world_load_checkpoint_buffer(h.w, good.data(), static_cast<std::int64_t>(good.size())) == BRC_OK);
  CHECK(brc_world_step(h.w, 1) == BRC_OK);
}
