#include "format/protocol_calls.hpp"

#include <cmath>
#include <sstream>

#include <cereal/archives/portable_binary.hpp>

#include "format/file_io.hpp"

namespace breccia {
namespace {

// Version 1 records: a cereal portable-binary image of the same fields.
template <class A>
void wall_fields_v1(A& ar, Wall& q) {
  std::uint8_t mode = static_cast<std::uint8_t>(q.mode);
  ar(q.normal.x, q.normal.y, q.offset, q.velocity, mode, q.target_stress, q.servo_alpha, q.max_speed,
     q.span_a, q.span_b, q.length, q.material, q.mu, q.force_n, q.force_t, q.contacts, q.stress);
  q.mode = static_cast<WallMode>(mode);
}

void decode_v1(std::string_view args, std::vector<Wall>& walls, std::vector<Material>& mats) {
  try {
    std::istringstream is{std::string(args), std::ios::binary};
    cereal::PortableBinaryInputArchive ar(is);
    std::uint32_t nw = 0, nm = 0;
    ar(nw, nm);
    if (nw > args.size() / 8 || nm > args.size() / 8) throw FileError("protocol_state: counts exceed the arguments");
    walls.resize(nw);
    mats.resize(nm);
    for (Wall& q : walls) wall_fields_v1(ar, q);
    for (Material& m : mats) ar(m.density, m.kn, m.ks, m.mu);
  } catch (const cereal::Exception& e) {
    throw FileError(std::string("protocol_state: truncated arguments (") + e.what() + ")");
  }
}

constexpr std::size_t kWallBytes = 8 * 12 + 1 + 4 * 4;  // 12 f64, the mode, 4 i32
constexpr std::size_t kMaterialBytes = 8 * 4;

void decode(std::string_view args, std::vector<Wall>& walls, std::vector<Material>& mats) {
  CallArgsReader r(kCallProtocolState, args);
  const std::uint32_t nw = r.u32("wall count"), nm = r.u32("material count");
  if (nw > r.remaining() / kWallBytes || nm > r.remaining() / kMaterialBytes)
    throw FileError("protocol_state: " + std::to_string(nw) + " walls and " + std::to_string(nm) +
                    " materials do not fit in the arguments");
  walls.resize(nw);
  mats.resize(nm);
  for (Wall& q : walls) {
    q.normal.x = r.f64("wall normal x");
    q.normal.y = r.f64("wall normal y");
    q.offset = r.f64("wall offset");
    q.velocity = r.f64("wall velocity");
    const std::uint8_t mode = r.u8("wall mode");
    if (mode > 1) throw FileError("protocol_state: wall mode " + std::to_string(mode));
    q.mode = static_cast<WallMode>(mode);
    q.target_stress = r.f64("wall target stress");
    q.servo_alpha = r.f64("wall servo alpha");
    q.max_speed = r.f64("wall max speed");
    q.span_a = r.i32("wall span a");
    q.span_b = r.i32("wall span b");
    q.length = r.f64("wall length");
    q.material = r.i32("wall material");
    q.mu = r.f64("wall friction");
    q.force_n = r.f64("wall normal force");
    q.force_t = r.f64("wall tangential force");
    q.contacts = r.i32("wall contacts");
    q.stress = r.f64("wall stress");
  }
  for (Material& m : mats) {
    m.density = r.f64("material density");
    m.kn = r.f64("material kn");
    m.ks = r.f64("material ks");
    m.mu = r.f64("material mu");
  }
  r.done();
}

}  // namespace

std::string encode_protocol_state(const World& w) {
  CallArgs a;
  a.u32(static_cast<std::uint32_t>(w.walls.size())).u32(static_cast<std::uint32_t>(w.materials.size()));
  for (const Wall& q : w.walls)
    a.f64(q.normal.x).f64(q.normal.y).f64(q.offset).f64(q.velocity).u8(static_cast<std::uint8_t>(q.mode))
        .f64(q.target_stress).f64(q.servo_alpha).f64(q.max_speed).i32(q.span_a).i32(q.span_b).f64(q.length)
        .i32(q.material).f64(q.mu).f64(q.force_n).f64(q.force_t).i32(q.contacts).f64(q.stress);
  for (const Material& m : w.materials) a.f64(m.density).f64(m.kn).f64(m.ks).f64(m.mu);
  return a.str();
}

void apply_protocol_state(World& w, std::string_view args, std::uint32_t format_version) {
  std::vector<Wall> walls;
  std::vector<Material> mats;
  if (format_version < 2)
    decode_v1(args, walls, mats);
  else
    decode(args, walls, mats);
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

std::string encode_boundary(const BoundaryLoads& b) {
  const FlexibleBoundary& f = b.flex;
  CallArgs a;
  a.u8(b.active ? 1 : 0).i32(f.sectors);
  a.array(f.vertex.data(), static_cast<std::int64_t>(f.vertex.size()));
  a.array(f.body.data(), static_cast<std::int64_t>(f.body.size()));
  a.f64(f.sxx).f64(f.syy).f64(f.area).f64(f.width).f64(f.height).f64(f.centroid.x).f64(f.centroid.y)
      .f64(f.sxx_applied).f64(f.syy_applied);
  a.i64(b.stage_start).i64(b.redetect_every).f64(b.target).f64(b.ramp_steps);
  a.array(f.prev_body.data(), static_cast<std::int64_t>(f.prev_body.size()));  // record format 4 on
  return a.str();
}

namespace {

// A function, not a global: the C API registers its calls during static
// initialisation, possibly before this file's globals exist.
std::vector<ArgSpec> boundary_args() {
  return {
    {ArgType::u8, "active"},       {ArgType::i32, "sectors"},        {ArgType::i32_array, "perimeter vertices"},
    {ArgType::i32_array, "perimeter bodies"}, {ArgType::f64, "sxx"}, {ArgType::f64, "syy"},
    {ArgType::f64, "area"},        {ArgType::f64, "width"},          {ArgType::f64, "height"},
    {ArgType::f64, "centroid x"},  {ArgType::f64, "centroid y"},     {ArgType::f64, "sxx applied"},
    {ArgType::f64, "syy applied"}, {ArgType::i64, "stage start"},    {ArgType::i64, "redetect every"},
    {ArgType::f64, "target"},      {ArgType::f64, "ramp steps"},
    {ArgType::rest, "fading perimeter bodies (record format 4 on)"}};
}

BoundaryLoads read_boundary(CallArgsReader& r) {
  BoundaryLoads b;
  FlexibleBoundary& f = b.flex;
  const std::uint8_t active = r.u8("active");
  f.sectors = r.i32("sectors");
  r.array(f.vertex, "perimeter vertices");
  r.array(f.body, "perimeter bodies");
  for (double* v : {&f.sxx, &f.syy, &f.area, &f.width, &f.height, &f.centroid.x, &f.centroid.y, &f.sxx_applied,
                    &f.syy_applied})
    *v = r.f64("boundary value");
  b.stage_start = r.i64("stage start");
  b.redetect_every = r.i64("redetect every");
  b.target = r.f64("target");
  b.ramp_steps = r.f64("ramp steps");
  if (active > 1) throw FileError("boundary: active flag " + std::to_string(active));
  b.active = active == 1;
  return b;
}

}  // namespace

void apply_boundary(World& w, std::string_view args, std::uint32_t format_version) {
  CallArgsReader r(kCallBoundary, args);
  BoundaryLoads b = read_boundary(r);
  if (format_version >= 4) r.array(b.flex.prev_body, "fading perimeter bodies");
  r.done();
  const FlexibleBoundary& f = b.flex;
  const auto nb = static_cast<std::int64_t>(w.bodies.size()), nv = static_cast<std::int64_t>(w.bodies.local.size());
  if (f.vertex.size() != f.body.size()) throw FileError("boundary: perimeter lists differ in length");
  for (std::size_t k = 0; k < f.body.size(); ++k)
    if (f.body[k] < 0 || f.body[k] >= nb || f.vertex[k] < 0 || f.vertex[k] >= nv)
      throw FileError("boundary: perimeter entry " + std::to_string(k) + " (body " + std::to_string(f.body[k]) +
                      ", vertex " + std::to_string(f.vertex[k]) + ") is not in the world");
  for (std::size_t k = 0; k < f.prev_body.size(); ++k)
    if (f.prev_body[k] < 0 || f.prev_body[k] >= nb)
      throw FileError("boundary: fading perimeter entry " + std::to_string(k) + " (body " +
                      std::to_string(f.prev_body[k]) + ") is not in the world");
  if (b.active && (f.sectors < 3 || b.redetect_every < 1 || !(b.ramp_steps >= 0.0) || !std::isfinite(b.ramp_steps) ||
                   !std::isfinite(f.sxx) || !std::isfinite(f.syy) || !std::isfinite(b.target)))
    throw FileError("boundary: bad schedule (sectors " + std::to_string(f.sectors) + ", redetect every " +
                    std::to_string(b.redetect_every) + " steps, non-finite stresses or ramp)");
  w.boundary = std::move(b);
}

std::vector<CallSpec> protocol_calls() {
  std::vector<CallSpec> v;
  v.push_back({std::string(kCallProtocolState),
               {{ArgType::u32, "wall count"}, {ArgType::u32, "material count"}, {ArgType::rest, "walls, materials"}},
               [](World& w, CallArgsReader& r, const CallChunk& c) {
                 apply_protocol_state(w, r.rest(), c.format_version);
               }});
  v.push_back({std::string(kCallBoundary), boundary_args(),
               [](World& w, CallArgsReader& r, const CallChunk& c) { apply_boundary(w, r.rest(), c.format_version); }});
  return v;
}

void apply_protocol_call(World& w, const CallChunk& call) { apply_call(w, call); }

void journal_protocol_start(RecordWriter& rec, const World& w) {
  if (w.boundary.active) rec.record_call(w.step, kCallBoundary, encode_boundary(w.boundary));
}

void journal_protocol_step(RecordWriter& rec, const World& w, bool stage_changed, std::string_view protocol_blob) {
  // A stage change edits walls and friction outside the step.
  if (stage_changed) rec.record_call(w.step, kCallProtocolState, encode_protocol_state(w));
  const std::int64_t checkpoints = rec.checkpoints_written();
  rec.after_step(w, protocol_blob);
  if (w.boundary.active && (stage_changed || rec.checkpoints_written() != checkpoints))
    rec.record_call(w.step, kCallBoundary, encode_boundary(w.boundary));
}

}  // namespace breccia
