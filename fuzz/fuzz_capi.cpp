// Fuzz target: the C API driven by a sequence of calls read from the input
// (each byte picks a call, the bytes after it its arguments, raw doubles
// included). After every call the world's invariants are checked, and a
// violation aborts (libFuzzer reports it):
//   - every status is a known one;
//   - a call that fails leaves the state hash unchanged, except a step that
//     marks the world failed (then saving it must be refused);
//   - a world that is not failed saves as a checkpoint, and that checkpoint
//     loads into another world with the same state hash.
// fuzz/corpus/capi holds seeds; tests/capi.cmake replays them in every build.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "breccia/breccia.h"

namespace {

struct Input {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t byte() { return n ? (--n, *p++) : 0; }
  bool done() const { return n == 0; }
  double real() {
    // Mostly ordinary numbers (small multiples of 0.01), sometimes raw bits.
    const std::uint8_t k = byte();
    if (k < 224) return (static_cast<int>(byte()) - 128) * 0.01 * (1 + k % 8);
    std::uint64_t u = 0;
    for (int b = 0; b < 8; ++b) u |= std::uint64_t{byte()} << (8 * b);
    double d;
    std::memcpy(&d, &u, 8);
    return d;
  }
};

[[noreturn]] void violated(const char* what) {
  std::fprintf(stderr, "invariant violated: %s (%s)\n", what, brc_last_error_message());
  std::abort();
}

void known(brc_status s) {
  if (std::strcmp(brc_status_name(s), "unknown") == 0 || std::strncmp(brc_status_name(s), "BRC_", 4) != 0)
    violated("unknown status");
}

std::uint64_t hash(const brc_world* w) {
  std::uint64_t h = 0;
  if (brc_world_state_hash(w, &h) != BRC_OK) violated("state hash of a live world");
  return h;
}

/// A failed-free world round-trips through a checkpoint with its hash.
void check_roundtrip(const brc_world* w, bool failed) {
  std::int64_t size = 0;
  const brc_status s = brc_world_save_checkpoint_buffer(w, nullptr, 0, &size);
  known(s);
  if (failed) {
    if (s == BRC_OK) violated("a failed world saved");
    return;
  }
  if (s != BRC_OK) violated("a world that did not fail cannot be saved");
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(size));
  if (brc_world_save_checkpoint_buffer(w, buf.data(), size, &size) != BRC_OK) violated("save into the buffer");
  brc_world_def def;
  brc_world_def_default(&def);
  brc_world* v = nullptr;
  if (brc_world_create(&def, &v) != BRC_OK) violated("create");
  if (brc_world_load_checkpoint_buffer(v, buf.data(), size) != BRC_OK) violated("a saved checkpoint does not load");
  if (hash(v) != hash(w)) violated("the loaded checkpoint has another state hash");
  brc_world_destroy(v);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Input in{data, size};
  brc_world_def def;
  brc_world_def_default(&def);
  def.config.dt = 1e-4;
  def.config.gravity_y = -9.81;
  def.refuse_unsafe_dt = static_cast<int32_t>(in.byte() & 1);
  brc_world* w = nullptr;
  if (brc_world_create(&def, &w) != BRC_OK) violated("create with the defaults");
  bool failed = false;
  for (int calls = 0; calls < 64 && !in.done(); ++calls) {
    const std::uint64_t before = hash(w);
    brc_status s = BRC_OK;
    bool may_fail_world = false;
    switch (in.byte() % 10) {
      case 0: {
        brc_material_def m;
        brc_material_def_default(&m);
        if (in.byte() & 1) m.density = in.real();
        if (in.byte() & 1) m.kn = in.real();
        if (in.byte() & 1) m.mu = in.real();
        int32_t id;
        s = brc_world_add_material(w, &m, &id);
        break;
      }
      case 1: {
        const int n = 3 + in.byte() % 6;
        std::vector<double> xy(2 * n);
        const double cx = in.real(), cy = in.real(), r = 0.01 + (in.byte() % 32) * 0.005;
        for (int k = 0; k < n; ++k) {  // a regular polygon, sometimes with raw vertices
          xy[2 * k] = cx + r * std::cos(6.283185307179586 * k / n);
          xy[2 * k + 1] = cy + r * std::sin(6.283185307179586 * k / n);
        }
        if (in.byte() % 8 == 0) xy[2 * (in.byte() % n)] = in.real();
        int32_t id;
        s = brc_world_add_polygon(w, xy.data(), n, static_cast<int32_t>(in.byte() % 3), &id);
        break;
      }
      case 2: {
        int32_t id;
        const double a = in.real(), b = in.real();
        s = brc_world_add_box_walls(w, a, b, a + 0.5 + std::fabs(in.real()), b + 0.5 + std::fabs(in.real()), 0, &id);
        break;
      }
      case 3:
        s = brc_world_step(w, in.byte() % 40);
        may_fail_world = true;
        break;
      case 4: {
        const double x = in.real(), y = in.real(), a = in.real();
        s = brc_world_set_positions(w, in.byte() % 4, 1, &x, &y, &a);
        break;
      }
      case 5: {
        const double vx = in.real(), vy = in.real(), om = in.real();
        s = brc_world_set_velocities(w, in.byte() % 4, 1, &vx, &vy, &om);
        break;
      }
      case 6: {
        brc_config c;
        brc_world_get_config(w, &c);
        c.dt = in.byte() & 1 ? in.real() : 1e-5 * (1 + in.byte());
        if (in.byte() & 1) c.gravity_x = in.real();
        if (in.byte() & 1) c.damp_t = in.real();
        s = brc_world_set_config(w, &c);
        break;
      }
      case 7:
        s = brc_world_set_wall(w, in.byte() % 5, in.byte() % 3, in.real(), in.real());
        break;
      case 8: {
        std::int32_t count = 0;
        s = brc_world_get_contacts(w, 0, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr,
                                   nullptr, nullptr, &count);
        if (s == BRC_OK && count > 0) {
          std::vector<double> depth(static_cast<std::size_t>(count));
          s = brc_world_get_contacts(w, count, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr,
                                     depth.data(), nullptr, &count);
          for (const double d : depth)
            if (!(d >= 0.0) && !failed) violated("a reported contact depth is negative or NaN");
        }
        break;
      }
      case 9:
        check_roundtrip(w, failed);
        break;
    }
    known(s);
    if (s != BRC_OK) {
      if (may_fail_world && s == BRC_STATE_ERROR && std::strstr(brc_last_error_message(), "marked failed")) {
        failed = true;
      } else if (hash(w) != before) {
        violated("a failed call changed the state");
      }
    }
    check_roundtrip(w, failed);
  }
  brc_world_destroy(w);
  return 0;
}
