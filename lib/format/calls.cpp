#include "format/calls.hpp"

#include <cmath>
#include <stdexcept>

#include "boundary/advance.hpp"
#include "format/file_io.hpp"

namespace breccia {

namespace {

std::int64_t read_step(CallArgsReader& r) {
  const std::int64_t n = r.i64("step count");
  if (n < 0) throw FileError("malformed \"step\" call arguments: negative count " + std::to_string(n));
  return n;
}

SetWallArgs read_set_wall(CallArgsReader& r) {
  SetWallArgs a;
  a.wall = r.i32("wall index");
  const std::uint8_t mode = r.u8("wall mode");
  a.value = r.f64("wall value");
  if (mode > 1) throw FileError("malformed \"set_wall\" call arguments: wall mode " + std::to_string(mode));
  a.mode = static_cast<WallMode>(mode);
  return a;
}

}  // namespace

std::string encode_step_args(std::int64_t n) { return CallArgs().i64(n).str(); }

std::int64_t decode_step_args(std::string_view args) {
  CallArgsReader r(kCallStep, args);
  const std::int64_t n = read_step(r);
  r.done();
  return n;
}

std::string encode_set_wall_args(const SetWallArgs& a) {
  return CallArgs().i32(a.wall).u8(static_cast<std::uint8_t>(a.mode)).f64(a.value).str();
}

SetWallArgs decode_set_wall_args(std::string_view args) {
  CallArgsReader r(kCallSetWall, args);
  const SetWallArgs a = read_set_wall(r);
  r.done();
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

std::vector<CallSpec> builtin_calls() {
  std::vector<CallSpec> v;
  v.push_back({std::string(kCallStep), {{ArgType::i64, "step count"}},
               [](World& w, CallArgsReader& r, const CallChunk&) { advance(w, read_step(r)); }});
  v.push_back({std::string(kCallSetWall),
               {{ArgType::i32, "wall index"}, {ArgType::u8, "wall mode"}, {ArgType::f64, "wall value"}},
               [](World& w, CallArgsReader& r, const CallChunk&) { set_wall(w, read_set_wall(r)); }});
  return v;
}

void apply_builtin_call(World& w, const CallChunk& call) { apply_call(w, call); }

}  // namespace breccia
