#include "format/oedometer_blob.hpp"

#include <sstream>

#include <cereal/archives/portable_binary.hpp>
#include <cereal/types/string.hpp>
#include <cereal/types/vector.hpp>

#include "format/blob_string.hpp"
#include "format/file_io.hpp"
#include "format/protocol_blob.hpp"

namespace breccia {
namespace {

constexpr std::string_view kTag = "OEDO";
// A damaged blob must not ask for a vast allocation: the lengths are bounded.
constexpr std::uint64_t kMaxItems = 1u << 16;

void check_size(std::uint64_t n, const char* what) {
  if (n > kMaxItems) throw FileError(std::string("oedometer blob: ") + what + " count out of range");
}

// A vector in cereal's layout (its length, then its items). cereal's own
// loader allocates the length it reads before reading an item, so a loaded
// length is checked first.
template <class A>
void vec(A& ar, std::vector<double>& v, const char* what) {
  if constexpr (A::is_loading::value) {
    cereal::size_type n = 0;
    ar(cereal::make_size_tag(n));
    check_size(n, what);
    v.resize(static_cast<std::size_t>(n));
    for (double& x : v) ar(x);
  } else {
    ar(v);
  }
}

template <class A>
void settings_fields(A& ar, OedometerSettings& o) {
  vec(ar, o.stresses, "stress");
  ar(o.unload_to, o.tolerance, o.balance, o.min_stage_steps, o.max_stage_steps, o.sieves);
}

template <class A>
void record_fields(A& ar, OedometerRecord& r) {
  ar(r.stage, r.unloading, r.target, r.sigma_v, r.sigma_v_bottom, r.sigma_h, r.k0, r.width, r.height);
  ar(r.void_ratio, r.porosity, r.bonds_broken, r.fragments, r.hardin_br, r.einav_br, r.fractal_dimension);
  ar(r.unbalanced, r.steps, r.step, r.balanced);
  vec(ar, r.passing, "grading");
}

template <class A>
void state_fields(A& ar, OedometerState& s) {
  ar(s.stage, s.stage_steps, s.solid_area, s.d_cut);
  vec(ar, s.sieves, "sieve");
  vec(ar, s.initial_passing, "grading");
}

}  // namespace

bool is_oedometer_blob(std::string_view blob) { return blob.substr(0, kTag.size()) == kTag; }

std::string encode_oedometer(const OedometerImage& c) {
  std::ostringstream os(std::ios::binary);
  os.write(kTag.data(), kTag.size());
  {
    cereal::PortableBinaryOutputArchive ar(os);
    OedometerImage q = c;
    std::uint32_t v = kOedometerBlobVersion;
    std::string series = encode_protocol({q.spec.base, BiaxialState{}, true});
    ar(v, series);
    settings_fields(ar, q.spec.settings);
    ar(q.spec.seed_index);
    state_fields(ar, q.state);
    std::uint64_t n = q.state.records.size();
    ar(n);
    for (OedometerRecord& r : q.state.records) record_fields(ar, r);
  }
  return os.str();
}

std::string encode_oedometer_settings(const OedometerSettings& s) {
  std::ostringstream os(std::ios::binary);
  {
    cereal::PortableBinaryOutputArchive ar(os);
    OedometerSettings q = s;
    settings_fields(ar, q);
  }
  return os.str();
}

OedometerImage decode_oedometer(std::string_view blob) {
  if (!is_oedometer_blob(blob))
    throw FileError("protocol blob: missing 'OEDO' tag (not an oedometer checkpoint)");
  OedometerImage c;
  try {
    std::istringstream is(std::string(blob.substr(kTag.size())), std::ios::binary);
    cereal::PortableBinaryInputArchive ar(is);
    std::uint32_t v = 0;
    std::string series;
    ar(v);
    if (v == 0 || v > kOedometerBlobVersion)
      throw FileError("oedometer blob: version " + std::to_string(v) + " not supported (this library reads 1.." +
                      std::to_string(kOedometerBlobVersion) + ")");
    load_blob_string(ar, series, blob.size(), "oedometer blob: series");
    c.spec.base = decode_protocol(series).spec;
    settings_fields(ar, c.spec.settings);
    ar(c.spec.seed_index);
    state_fields(ar, c.state);
    std::uint64_t n = 0;
    ar(n);
    check_size(n, "stage");
    c.state.records.resize(n);
    for (OedometerRecord& r : c.state.records) record_fields(ar, r);
  } catch (const cereal::Exception& e) {
    throw FileError(std::string("oedometer blob: truncated or malformed (") + e.what() + ")");
  } catch (const std::length_error& e) {
    throw FileError(std::string("oedometer blob: malformed (") + e.what() + ")");
  } catch (const std::bad_alloc&) {
    throw FileError("oedometer blob: malformed (a length out of range)");
  }
  return c;
}

std::string canonical_oedometer_blob(std::string_view blob) {
  OedometerImage c = decode_oedometer(blob);
  c.spec.base.name.clear();
  c.spec.base.step.threads = 1;
  c.spec.base.step.simd = SimdLevel::automatic;
  return encode_oedometer(c);
}

}  // namespace breccia
