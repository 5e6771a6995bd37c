#include "io/protocol_calls.hpp"

#include <cmath>
#include <sstream>

#include <cereal/archives/portable_binary.hpp>

#include "io/calls.hpp"
#include "io/file_io.hpp"

namespace breccia {
namespace {

template <class A>
void wall_fields(A& ar, Wall& q) {
  std::uint8_t mode = static_cast<std::uint8_t>(q.mode);
  ar(q.normal.x, q.normal.y, q.offset, q.velocity, mode, q.target_stress, q.servo_alpha, q.max_speed,
     q.span_a, q.span_b, q.length, q.material, q.mu, q.force_n, q.force_t, q.contacts, q.stress);
  q.mode = static_cast<WallMode>(mode);
}

}  // namespace

std::string encode_protocol_state(const World& w) {
  std::ostringstream os(std::ios::binary);
  {
    cereal::PortableBinaryOutputArchive ar(os);
    std::uint32_t nw = static_cast<std::uint32_t>(w.walls.size()), nm = static_cast<std::uint32_t>(w.materials.size());
    ar(nw, nm);
    for (Wall q : w.walls) wall_fields(ar, q);
    for (Material m : w.materials) ar(m.density, m.kn, m.ks, m.mu);
  }
  return os.str();
}

void apply_protocol_state(World& w, std::string_view args) {
  std::vector<Wall> walls;
  std::vector<Material> mats;
  try {
    std::istringstream is{std::string(args), std::ios::binary};
    cereal::PortableBinaryInputArchive ar(is);
    std::uint32_t nw = 0, nm = 0;
    ar(nw, nm);
    if (nw > args.size() / 8 || nm > args.size() / 8) throw FileError("protocol_state: counts exceed the arguments");
    walls.resize(nw);
    mats.resize(nm);
    for (Wall& q : walls) wall_fields(ar, q);
    for (Material& m : mats) ar(m.density, m.kn, m.ks, m.mu);
  } catch (const cereal::Exception& e) {
    throw FileError(std::string("protocol_state: truncated arguments (") + e.what() + ")");
  }
  if (mats.size() != w.materials.size()) throw FileError("protocol_state: material count differs from the world's");
  for (const Wall& q : walls) {
    const auto nwalls = static_cast<std::int32_t>(walls.size());
    if (q.material < 0 || q.material >= static_cast<std::int32_t>(mats.size()) || q.span_a >= nwalls ||
        q.span_b >= nwalls || static_cast<std::uint8_t>(q.mode) > 1 || !std::isfinite(q.offset))
      throw FileError("protocol_state: a wall refers to a material or wall that does not exist");
  }
  // The servo's integral gain is set when the walls are made and no stage
  // changes it: keep the world's.
  for (std::size_t k = 0; k < walls.size() && k < w.walls.size(); ++k) walls[k].servo_integral = w.walls[k].servo_integral;
  w.walls = std::move(walls);
  w.materials = std::move(mats);
  invalidate_caches(w);
}

void apply_protocol_call(World& w, const CallChunk& call) {
  if (call.name == kCallProtocolState) apply_protocol_state(w, call.args);
  else apply_builtin_call(w, call);
}

}  // namespace breccia
