#include "format/protocol_blob.hpp"

#include <cstdio>
#include <sstream>

#include <cereal/archives/portable_binary.hpp>
#include <cereal/types/string.hpp>

#include "format/crush_blob.hpp"
#include "format/crush_diff.hpp"
#include "format/oedometer_blob.hpp"
#include "format/file_io.hpp"
#include "format/state_hash.hpp"

namespace breccia {
namespace {

template <class A, class E>
void en(A& ar, E& e) {
  std::uint8_t u = static_cast<std::uint8_t>(e);
  ar(u);
  e = static_cast<E>(u);
}

template <class A>
void spec_fields(A& ar, BiaxialSpec& s, std::uint32_t version) {
  ar(s.name);
  ar(s.material.density, s.material.kn, s.material.ks, s.material.mu);
  auto& c = s.step;
  ar(c.dt, c.damp_t, c.damp_r, c.gravity.x, c.gravity.y, c.skin, c.dt_safety, c.threads);
  en(ar, c.law);
  en(ar, c.simd);
  auto& g = s.generation;
  ar(g.count, g.min_vertices, g.max_vertices, g.d_min, g.d_max, g.log_uniform, g.seed);
  en(ar, g.region);
  auto& b = s.breakage;
  ar(b.enabled, b.k_min, b.k_max, b.lambda, b.min_edge_fraction, b.strength.sigma_t, b.strength.sigma_c,
     b.strength.cohesion, b.strength.mu_b);
  en(ar, b.method);
  auto& bd = s.boundary;
  ar(bd.wall_friction, bd.servo_alpha, bd.max_wall_speed, bd.perimeter_sectors, bd.redetect_every);
  en(ar, bd.kind);
  ar(s.compaction.sigma3, s.compaction.tolerance, s.compaction.balance, s.compaction.min_steps,
     s.compaction.max_steps, s.compaction.friction, s.shear.strain_rate, s.shear.final_strain, s.output_every);
  if (version >= 2)
    ar(s.stiffness_scale, b.strength_scale, b.unbreakable, b.width, bd.servo_integral);
  if (version >= 3)
    ar(b.weibull.modulus, b.weibull.reference_diameter, b.weibull.size_exponent, s.dt_critical_fraction);
}

// The lowest version that holds the image (kProtocolBlobVersion's comment).
std::uint32_t blob_version(const ProtocolImage& p) {
  if (!p.state.flex.prev_body.empty()) return 4;
  const WeibullStrength& w = p.spec.breakage.weibull;
  const bool v3 = w.modulus != 0.0 || w.reference_diameter != 0.0 || w.size_exponent != -1.0 ||
                  p.spec.dt_critical_fraction != 0.0;
  return v3 ? 3 : 2;
}

template <class A>
void state_fields(A& ar, BiaxialState& st) {
  en(ar, st.stage);
  ar(st.stage_steps, st.h0, st.w0, st.a0, st.t0, st.unbalanced, st.compaction_converged);
  auto& f = st.flex;
  ar(f.sectors, f.sxx, f.syy, f.area, f.width, f.height, f.centroid.x, f.centroid.y, f.sxx_applied,
     f.syy_applied);
}

}  // namespace

std::string encode_protocol(const ProtocolImage& p) {
  std::ostringstream os(std::ios::binary);
  os.write("BIAX", 4);
  {
    cereal::PortableBinaryOutputArchive ar(os);
    ProtocolImage q = p;
    std::uint32_t v = blob_version(q);
    ar(v, q.shear);
    spec_fields(ar, q.spec, v);
    state_fields(ar, q.state);
    const std::uint64_t n = q.state.flex.vertex.size();
    ar(n);
    for (std::uint64_t k = 0; k < n; ++k) ar(q.state.flex.vertex[k], q.state.flex.body[k]);
    if (v >= 4) {
      const std::uint64_t m = q.state.flex.prev_body.size();
      ar(m);
      for (std::uint64_t k = 0; k < m; ++k) ar(q.state.flex.prev_body[k]);
    }
  }
  return os.str();
}

ProtocolImage decode_protocol(std::string_view blob) {
  if (blob.size() < 4 || blob.substr(0, 4) != "BIAX")
    throw FileError("protocol blob: missing 'BIAX' tag (not a biaxial test checkpoint)");
  ProtocolImage p;
  try {
    std::istringstream is(std::string(blob.substr(4)), std::ios::binary);
    cereal::PortableBinaryInputArchive ar(is);
    std::uint32_t v = 0;
    ar(v);
    if (v == 0 || v > kProtocolBlobVersion)
      throw FileError("protocol blob: version " + std::to_string(v) + " not supported (this library reads 1.." +
                      std::to_string(kProtocolBlobVersion) + ")");
    ar(p.shear);
    spec_fields(ar, p.spec, v);
    state_fields(ar, p.state);
    std::uint64_t n = 0;
    ar(n);
    if (n > blob.size() / 8) throw FileError("protocol blob: perimeter count " + std::to_string(n) + " exceeds the blob");
    p.state.flex.vertex.resize(n);
    p.state.flex.body.resize(n);
    for (std::uint64_t k = 0; k < n; ++k) ar(p.state.flex.vertex[k], p.state.flex.body[k]);
    if (v >= 4) {
      std::uint64_t m = 0;
      ar(m);
      if (m > blob.size() / 4)
        throw FileError("protocol blob: fading perimeter count " + std::to_string(m) + " exceeds the blob");
      p.state.flex.prev_body.resize(m);
      for (std::uint64_t k = 0; k < m; ++k) ar(p.state.flex.prev_body[k]);
    }
  } catch (const cereal::Exception& e) {
    throw FileError(std::string("protocol blob: truncated or malformed (") + e.what() + ")");
  }
  if (static_cast<std::uint8_t>(p.state.stage) > 2) throw FileError("protocol blob: bad stage");
  return p;
}

namespace {

/// The part of a blob that changes the future: no name, threads or SIMD level.
ProtocolImage canonical(ProtocolImage p) {
  p.spec.name.clear();
  p.spec.step.threads = 1;
  p.spec.step.simd = SimdLevel::automatic;
  return p;
}

std::string num_text(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

std::uint64_t protocol_hash(std::string_view blob) {
  if (blob.empty()) return 0;
  std::string canon;
  try {
    canon = is_crush_blob(blob)       ? canonical_crush_blob(blob)
            : is_oedometer_blob(blob) ? canonical_oedometer_blob(blob)
                                      : encode_protocol(canonical(decode_protocol(blob)));
  } catch (const FileError&) {
    canon = std::string(blob);
  }
  return xxh3({reinterpret_cast<const std::uint8_t*>(canon.data()), canon.size()});
}

std::string protocol_difference(std::string_view a, std::string_view b) {
  if (protocol_hash(a) == protocol_hash(b)) return {};
  if (a.empty() || b.empty()) return a.empty() ? "no protocol -> a protocol" : "a protocol -> no protocol";
  if (is_crush_blob(a) || is_crush_blob(b)) {
    if (is_crush_blob(a) && is_crush_blob(b)) return "crush: " + crush_difference(a, b);
    return is_crush_blob(a) ? "a crush -> another test" : "another test -> a crush";
  }
  ProtocolImage pa, pb;
  try {
    pa = canonical(decode_protocol(a));
    pb = canonical(decode_protocol(b));
  } catch (const FileError& e) {
    return std::string("a protocol blob does not decode: ") + e.what();
  }
  std::string out;
  auto item = [&](const char* name, const std::string& x, const std::string& y) {
    if (x == y) return;
    out += (out.empty() ? "" : "; ") + std::string(name) + " " + x + " -> " + y;
  };
  // The fields a test is most often told apart by, then the parts as a whole.
  item("stage", stage_name(pa.state.stage), stage_name(pb.state.stage));
  item("stage_steps", std::to_string(pa.state.stage_steps), std::to_string(pb.state.stage_steps));
  item("shear", pa.shear ? "yes" : "no", pb.shear ? "yes" : "no");
  item("compaction.sigma3 (Pa)", num_text(pa.spec.compaction.sigma3), num_text(pb.spec.compaction.sigma3));
  item("shear.strain_rate (1/s)", num_text(pa.spec.shear.strain_rate), num_text(pb.spec.shear.strain_rate));
  item("shear.final_strain", num_text(pa.spec.shear.final_strain), num_text(pb.spec.shear.final_strain));
  if (out.empty()) {
    ProtocolImage sa = pa, sb = pb;
    sa.state = sb.state = BiaxialState{};
    sa.shear = sb.shear = true;
    out = encode_protocol(sa) != encode_protocol(sb) ? "other fields of the test's spec"
                                                    : "other fields of the test's controller state";
  }
  return out;
}

}  // namespace breccia
