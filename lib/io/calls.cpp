#include "io/calls.hpp"

#include <cmath>
#include <stdexcept>

#include "io/file_io.hpp"

namespace breccia {

namespace {
std::span<const std::uint8_t> as_bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}
}  // namespace

std::string encode_step_args(std::int64_t n) {
  ByteWriter w;
  w.i64(n);
  return std::string(w.bytes.begin(), w.bytes.end());
}

std::int64_t decode_step_args(std::string_view args) {
  ByteReader r(as_bytes(args));
  const std::int64_t n = r.i64("step count");
  if (r.remaining() != 0 || n < 0) throw FileError("malformed \"step\" call arguments");
  return n;
}

std::string encode_set_wall_args(const SetWallArgs& a) {
  ByteWriter w;
  w.i32(a.wall);
  w.u8(static_cast<std::uint8_t>(a.mode));
  w.f64(a.value);
  return std::string(w.bytes.begin(), w.bytes.end());
}

SetWallArgs decode_set_wall_args(std::string_view args) {
  ByteReader r(as_bytes(args));
  SetWallArgs a;
  a.wall = r.i32("wall index");
  const std::uint8_t mode = r.u8("wall mode");
  a.value = r.f64("wall value");
  if (r.remaining() != 0 || mode > 1) throw FileError("malformed \"set_wall\" call arguments");
  a.mode = static_cast<WallMode>(mode);
  return a;
}

void set_wall(World& w, const SetWallArgs& a) {
  if (a.wall < 0 || static_cast<std::size_t>(a.wall) >= w.walls.size())
    throw std::invalid_argument("set_wall: wall " + std::to_string(a.wall) + " out of range [0, " +
                                std::to_string(w.walls.size()) + ")");
  if (!std::isfinite(a.value)) throw std::invalid_argument("set_wall: value must be finite");
  Wall& q = w.walls[a.wall];
  q.mode = a.mode;
  if (a.mode == WallMode::velocity)
    q.velocity = a.value;
  else
    q.target_stress = a.value;
}

void apply_builtin_call(World& w, const CallChunk& call) {
  if (call.name == kCallSetWall) {
    set_wall(w, decode_set_wall_args(call.args));
  } else if (call.name == kCallStep) {
    step_world(w, decode_step_args(call.args));
  } else {
    throw std::invalid_argument("unknown call \"" + call.name + "\" at step " + std::to_string(call.step) +
                                " (not a built-in; pass an apply callback that handles it)");
  }
}

}  // namespace breccia
