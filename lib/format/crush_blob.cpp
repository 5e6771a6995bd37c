#include "format/crush_blob.hpp"

#include <sstream>

#include <cereal/archives/portable_binary.hpp>
#include <cereal/types/string.hpp>

#include "format/blob_string.hpp"
#include "format/file_io.hpp"
#include "format/protocol_blob.hpp"

namespace breccia {
namespace {

constexpr std::string_view kTag = "CRSH";

template <class A, class E>
void en(A& ar, E& e) {
  std::uint8_t u = static_cast<std::uint8_t>(e);
  ar(u);
  e = static_cast<E>(u);
}

template <class A>
void settings_fields(A& ar, CrushSettings& c) {
  ar(c.platen_speed, c.speed_fraction, c.platen_friction, c.force_drop, c.max_displacement, c.dt_fraction,
     c.sample_every, c.random_orientation, c.split_fraction);
}

template <class A>
void crush_fields(A& ar, CrushSpec& s, CrushState& st) {
  ar(s.diameter, s.size_index, s.grain_index);
  settings_fields(ar, s.settings);
  en(ar, st.stage);
  en(ar, st.end);
  ar(st.steps, st.gap0, st.speed, st.peak_force, st.peak_displacement, st.peak_step, st.first_break_step,
     st.first_break_force, st.first_break_displacement, st.largest_fragment);
}

}  // namespace

bool is_crush_blob(std::string_view blob) { return blob.substr(0, kTag.size()) == kTag; }

std::string encode_crush(const CrushImage& c) {
  std::ostringstream os(std::ios::binary);
  os.write(kTag.data(), kTag.size());
  {
    cereal::PortableBinaryOutputArchive ar(os);
    CrushImage q = c;
    std::uint32_t v = kCrushBlobVersion;
    std::string series = encode_protocol({q.spec.base, BiaxialState{}, true});
    ar(v, series);
    crush_fields(ar, q.spec, q.state);
  }
  return os.str();
}

std::string encode_crush_settings(const CrushSettings& s) {
  std::ostringstream os(std::ios::binary);
  {
    cereal::PortableBinaryOutputArchive ar(os);
    CrushSettings q = s;
    settings_fields(ar, q);
  }
  return os.str();
}

CrushImage decode_crush(std::string_view blob) {
  if (!is_crush_blob(blob)) throw FileError("protocol blob: missing 'CRSH' tag (not a crush checkpoint)");
  CrushImage c;
  try {
    std::istringstream is(std::string(blob.substr(kTag.size())), std::ios::binary);
    cereal::PortableBinaryInputArchive ar(is);
    std::uint32_t v = 0;
    std::string series;
    ar(v);
    if (v == 0 || v > kCrushBlobVersion)
      throw FileError("crush blob: version " + std::to_string(v) + " not supported (this library reads 1.." +
                      std::to_string(kCrushBlobVersion) + ")");
    load_blob_string(ar, series, blob.size(), "crush blob: series");
    c.spec.base = decode_protocol(series).spec;
    crush_fields(ar, c.spec, c.state);
  } catch (const cereal::Exception& e) {
    throw FileError(std::string("crush blob: truncated or malformed (") + e.what() + ")");
  }
  if (static_cast<std::uint8_t>(c.state.stage) > 1 || static_cast<std::uint8_t>(c.state.end) > 3)
    throw FileError("crush blob: bad stage or end");
  return c;
}

std::string canonical_crush_blob(std::string_view blob) {
  CrushImage c = decode_crush(blob);
  c.spec.base.name.clear();
  c.spec.base.step.threads = 1;
  c.spec.base.step.simd = SimdLevel::automatic;
  return encode_crush(c);
}

}  // namespace breccia
