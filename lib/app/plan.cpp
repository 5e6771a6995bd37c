#include "app/plan.hpp"

#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "app/crush_plan.hpp"
#include "app/oedometer_plan.hpp"
#include "app/json_file.hpp"
#include "app/path_name.hpp"
#include "format/checkpoint.hpp"
#include "format/crush_blob.hpp"
#include "format/oedometer_blob.hpp"
#include "format/file_io.hpp"
#include "format/protocol_blob.hpp"

namespace fs = std::filesystem;

namespace breccia {
namespace {

constexpr const char* kSpecFormat = "breccia-test-spec";
constexpr const char* kPlanFormat = "breccia-plan";
// Version 2: spec files carry fields_hash; plans of version 1 are planned again.
constexpr int kFormatVersion = 2;

std::string to_hex(const std::string& bytes) {
  static const char* d = "0123456789abcdef";
  std::string out;
  out.reserve(2 * bytes.size());
  for (const unsigned char c : bytes) {
    out += d[c >> 4];
    out += d[c & 15];
  }
  return out;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

std::string from_hex(const std::string& hex, const std::string& origin) {
  if (hex.size() % 2) throw std::runtime_error(origin + ": protocol_blob has an odd number of hex digits");
  std::string out(hex.size() / 2, '\0');
  for (std::size_t k = 0; k < out.size(); ++k) {
    const int hi = hex_digit(hex[2 * k]), lo = hex_digit(hex[2 * k + 1]);
    if (hi < 0 || lo < 0) throw std::runtime_error(origin + ": protocol_blob is not lower-case hex");
    out[k] = static_cast<char>(hi * 16 + lo);
  }
  return out;
}

std::string hash_of(const std::string& bytes) {
  return hex64(xxh3({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}));
}

// The readable copy of a spec: every parameter, SI units as in the struct.
nlohmann::ordered_json readable(const BiaxialSpec& s) {
  const auto& b = s.breakage;
  nlohmann::ordered_json j = {
          {"material", {{"density_kg_m3", s.material.density}, {"kn_n_m", s.material.kn}, {"ks_n_m", s.material.ks},
                        {"mu", s.material.mu}, {"contact_stiffness_scale", s.stiffness_scale}}},
          {"step", {{"dt_s", s.step.dt}, {"damping_translational_per_s", s.step.damp_t},
                    {"damping_rotational_per_s", s.step.damp_r}, {"gravity_m_s2", {s.step.gravity.x, s.step.gravity.y}},
                    {"skin_m", s.step.skin}, {"dt_safety", s.step.dt_safety},
                    {"contact_law", s.step.law == ContactLaw::area_depth ? "area_depth" : "energy_conserving"}}},
          {"generation", {{"count", s.generation.count},
                          {"vertices", {s.generation.min_vertices, s.generation.max_vertices}},
                          {"d_min_m", s.generation.d_min}, {"d_max_m", s.generation.d_max},
                          {"log_uniform", s.generation.log_uniform},
                          {"region", s.generation.region == Region::circle ? "circle" : "box"},
                          {"seed", s.generation.seed}}},
          {"breakage", {{"enabled", b.enabled}, {"split", b.method == SplitMethod::voronoi ? "voronoi" : "chords"},
                        {"subparticles", {b.k_min, b.k_max}}, {"lambda", b.lambda}, {"bond_width", b.width},
                        {"min_bond_edge_fraction", b.min_edge_fraction}, {"sigma_t_pa", b.strength.sigma_t},
                        {"sigma_c_pa", b.strength.sigma_c}, {"cohesion_pa", b.strength.cohesion},
                        {"mu_b", b.strength.mu_b}, {"strength_scale", b.strength_scale},
                        {"unbreakable", b.unbreakable}}},
          {"boundary", {{"kind", s.boundary.kind == BoundaryKind::walls ? "walls" : "flexible"},
                        {"wall_friction", s.boundary.wall_friction}, {"servo_alpha", s.boundary.servo_alpha},
                        {"servo_integral_per_s", s.boundary.servo_integral},
                        {"max_wall_speed_m_s", s.boundary.max_wall_speed},
                        {"perimeter_sectors", s.boundary.perimeter_sectors},
                        {"redetect_every", s.boundary.redetect_every}}},
          {"compaction", {{"sigma3_pa", s.compaction.sigma3}, {"tolerance", s.compaction.tolerance},
                          {"balance", s.compaction.balance}, {"min_steps", s.compaction.min_steps},
                          {"max_steps", s.compaction.max_steps}, {"friction", s.compaction.friction}}},
          {"shear", {{"strain_rate_per_s", s.shear.strain_rate}, {"final_strain", s.shear.final_strain}}},
          {"output_every", s.output_every}};
  // Only when set, so that the spec files of a test without them are unchanged.
  if (s.dt_critical_fraction > 0.0) j["step"]["dt_critical_fraction"] = s.dt_critical_fraction;
  if (b.weibull.on())
    j["breakage"]["weibull"] = {{"modulus", b.weibull.modulus},
                                {"reference_diameter_m", b.weibull.reference_diameter},
                                {"size_exponent", b.weibull.exponent()}};
  return j;
}

// A spec with what does not change the bits normalised: the hash of physics.
std::string physics_blob(BiaxialSpec s, bool shear) {
  s.name.clear();
  s.step.threads = 1;
  s.step.simd = SimdLevel::automatic;
  return encode_protocol({s, BiaxialState{}, shear});
}

// The hash that covers every field of a spec file but itself: the compact
// text of the object without "fields_hash" (nlohmann keeps the key order and
// writes each number back as it was read).
std::string fields_hash(OrderedJson j) {
  j.erase("fields_hash");
  return hash_of(j.dump());
}

void write_text_atomic(const std::string& path, const std::string& text) {
  write_file_atomic(path, {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
}

}  // namespace

std::string build_layout_hash() { return hex64(layout_hash()); }
std::string build_version() { return BRECCIA_VERSION_STRING; }

std::string scenario_hash(const Scenario& sc) {
  std::string all = sc.shear ? "shear;" : "compaction;";
  all += sc.quick ? "quick;" : "full;";
  for (const BiaxialSpec* s : {&sc.series_a, &sc.series_b, &sc.series_binf}) all += physics_blob(*s, sc.shear);
  // A crush campaign: its settings too (not its sizes or grain count, as a
  // biaxial campaign's hash leaves out its pressures and seeds).
  if (sc.test == TestKind::crush) all += "crush;" + crush_settings_bytes(sc.crush.settings);
  if (sc.test == TestKind::oedometer) all += "oedometer;" + oedometer_settings_bytes(sc.oedometer);
  return hash_of(all);
}

void stamp_plan_identity(PlannedTest& t, const Plan& p) {
  t.spec_hash = hash_of(t.blob);
  t.scenario_name = p.scenario_name;
  t.quick = p.quick;
  t.scenario_hash = p.scenario_hash;
  t.layout_hash = p.layout_hash;
  t.version = p.version;
}

Plan make_plan(const Scenario& sc) {
  if (sc.test == TestKind::crush) return make_crush_plan(sc);
  if (sc.test == TestKind::oedometer) return make_oedometer_plan(sc);
  Plan p;
  p.scenario_name = sc.name;
  p.quick = sc.quick;
  p.scenario_hash = scenario_hash(sc);
  p.layout_hash = build_layout_hash();
  p.version = build_version();
  // Each test runs into a folder of its name: names must be folder names,
  // and no two alike (the scenario reader and the CLI say which key clashed).
  if (const std::string why = repeated_series(sc.series); !why.empty())
    throw std::invalid_argument("the campaign's series: " + why);
  if (const std::string why = sigma3_clash(sc.sigma3_mpa); !why.empty())
    throw std::invalid_argument("the campaign's sigma3_mpa: " + why);
  std::set<std::string> names;
  for (const char se : sc.series)
    for (const double s3 : sc.sigma3_mpa)
      for (int k = 0; k < sc.seeds; ++k) {
        PlannedTest t;
        const BiaxialSpec spec = sc.test_spec(se, s3, sc.first_seed + k);
        t.name = spec.name;
        if (!names.insert(t.name).second) throw std::invalid_argument("two tests of the campaign are named " + t.name);
        if (const std::string fault = path_name_fault(t.name); !fault.empty())
          throw std::invalid_argument(path_name_error("test name", t.name, fault));
        t.series = se;
        t.sigma3_mpa = s3;
        t.seed_index = sc.first_seed + k;
        t.seed = spec.generation.seed;
        t.shear = sc.shear;
        t.checkpoint_every = sc.checkpoint_every;
        t.blob = encode_protocol({spec, BiaxialState{}, sc.shear});
        // Both paths (a campaign's thread, a spec file) run the decoded spec.
        t.spec = decode_protocol(t.blob).spec;
        stamp_plan_identity(t, p);
        p.tests.push_back(std::move(t));
      }
  return p;
}

std::string test_spec_json(const PlannedTest& t) {
  nlohmann::ordered_json j;
  j["format"] = kSpecFormat;
  j["format_version"] = kFormatVersion;
  j["name"] = t.name;
  j["series"] = series_name(t.series);
  j["sigma3_mpa"] = t.sigma3_mpa;
  j["seed_index"] = t.seed_index;
  j["seed"] = t.seed;
  j["shear"] = t.shear;
  j["checkpoint_every"] = t.checkpoint_every;
  j["scenario"] = {{"name", t.scenario_name}, {"quick", t.quick}, {"hash", t.scenario_hash}};
  j["build"] = {{"layout_hash", t.layout_hash}, {"breccia_version", t.version}};
  j["spec_hash"] = t.spec_hash;
  if (t.is_crush) add_crush_spec_json(j, t);
  if (t.is_oedometer) add_oedometer_spec_json(j, t);
  j["resolved"] = readable(t.spec);
  j["resolved_note"] = "for reading: the test runs protocol_blob, the same spec bit for bit";
  j["protocol_blob"] = to_hex(t.blob);
  j["fields_hash"] = fields_hash(j);
  return j.dump(2) + "\n";
}

namespace {

// The fields of a spec file, each of its type and range.
PlannedTest spec_fields(const JsonFields& f) {
  PlannedTest t;
  t.name = f.string("name");
  const std::string series = f.string("series");
  t.series = series_code(series);
  if (!t.series) f.fail("series", "\"" + series + "\" is not A, B or B-inf");
  t.sigma3_mpa = f.number("sigma3_mpa", 1e-6, 1e4);
  t.seed_index = static_cast<int>(f.integer("seed_index", 0, INT32_MAX));
  t.seed = f.unsigned_integer("seed");
  t.shear = f.boolean("shear");
  t.checkpoint_every = f.integer("checkpoint_every", 0, INT64_MAX / 2);
  const JsonFields sc = f.sub("scenario"), b = f.sub("build");
  t.scenario_name = sc.string("name");
  t.quick = sc.boolean("quick");
  t.scenario_hash = sc.string("hash");
  t.layout_hash = b.string("layout_hash");
  t.version = b.string("breccia_version");
  t.spec_hash = f.string("spec_hash");
  return t;
}

// What the blob says must be what the fields say.
void check_against_blob(const PlannedTest& t, bool blob_shear, const std::string& path) {
  auto differ = [&](const std::string& field, const std::string& file, const std::string& blob) {
    throw std::runtime_error(path + ": " + field + " " + file + " differs from the protocol_blob's " + blob +
                             " (the file was edited: plan again)");
  };
  if (t.spec.name != t.name) differ("name", "\"" + t.name + "\"", "\"" + t.spec.name + "\"");
  if (blob_shear != t.shear) differ("shear", t.shear ? "true" : "false", blob_shear ? "true" : "false");
  if (t.spec.generation.seed != t.seed) differ("seed", std::to_string(t.seed), std::to_string(t.spec.generation.seed));
  if (t.spec.compaction.sigma3 != t.sigma3_mpa * 1e6)
    differ("sigma3_mpa", std::to_string(t.sigma3_mpa), std::to_string(t.spec.compaction.sigma3 / 1e6));
}

}  // namespace

PlannedTest read_test_spec(const std::string& path) {
  const OrderedJson j = read_json_file(path, "test spec");
  if (!j.is_object() || !j.contains("format") || j["format"] != kSpecFormat)
    throw std::runtime_error(path + " is not a breccia test spec (written by `breccia plan`)");
  const JsonFields f(j, path);
  const std::int64_t version = f.integer("format_version", 0, INT32_MAX);
  if (version != kFormatVersion)
    throw std::runtime_error(path + ": test spec format " + std::to_string(version) + " is not this build's (" +
                             std::to_string(kFormatVersion) + "): plan again");
  PlannedTest t = spec_fields(f);
  t.blob = from_hex(f.string("protocol_blob"), path);
  if (hash_of(t.blob) != t.spec_hash)
    throw std::runtime_error(path + ": protocol_blob does not match spec_hash " + t.spec_hash +
                             " (the file was changed or damaged: plan again)");
  bool shear = false;
  try {
    if (is_crush_blob(t.blob)) {
      t.is_crush = true;
      t.crush = decode_crush(t.blob).spec;
      t.spec = t.crush.base;
      shear = t.shear;  // (a crush has no stages: its blob holds no such flag)
      check_crush_spec_fields(f, t);
    } else if (is_oedometer_blob(t.blob)) {
      t.is_oedometer = true;
      t.oedometer = decode_oedometer(t.blob).spec;
      t.spec = t.oedometer.base;
      shear = t.shear;  // (nor has an oedometer test)
      check_oedometer_spec_fields(f, t);
    } else {
      const ProtocolImage img = decode_protocol(t.blob);
      t.spec = img.spec;
      shear = img.shear;
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": protocol_blob: " + e.what());
  }
  check_against_blob(t, shear, path);
  // The fields the blob does not hold (series, sample, checkpoints, the
  // scenario and build, the readable copy) are covered by fields_hash.
  if (f.string("fields_hash") != fields_hash(j))
    throw std::runtime_error(path + ": its fields do not match fields_hash (the file was edited or damaged: "
                             "plan again)");
  // The name becomes the test's folder: one that would leave the plan's
  // folder is refused before anything is written.
  if (const std::string fault = path_name_fault(t.name); !fault.empty())
    throw std::runtime_error(path + ": " + path_name_error("name", t.name, fault));
  return t;
}

void write_plan(const Plan& plan, const std::string& dir, bool force) {
  const std::string manifest = dir + "/plan.json";
  std::error_code ec;
  if (!force && fs::exists(manifest, ec)) {
    const OrderedJson old = read_json_file(manifest, "plan");
    const JsonFields of(old, manifest);
    const std::string sh = of.string("scenario_hash"), lh = of.string("layout_hash");
    if (sh != plan.scenario_hash || lh != plan.layout_hash)
      throw std::runtime_error(dir + " holds the plan of another " +
                               std::string(sh != plan.scenario_hash ? "scenario (scenario hash " + sh + ", this one " +
                                                                          plan.scenario_hash + ")"
                                                                    : "build (layout hash " + lh + ", this one " +
                                                                          plan.layout_hash + ")") +
                               ": choose another --out, or add --force to replace it");
  }
  // Every name checked before the first file is written.
  std::vector<std::string> rels;
  std::set<std::string> names;
  for (const auto& t : plan.tests) {
    rels.push_back(path_in("specs", t.name, "test name") + ".json");
    if (!names.insert(t.name).second) throw std::invalid_argument("the plan has two tests named " + t.name);
  }
  fs::create_directories(dir + "/specs");
  nlohmann::ordered_json tests = nlohmann::ordered_json::array();
  std::string list;
  for (std::size_t k = 0; k < plan.tests.size(); ++k) {
    const PlannedTest& t = plan.tests[k];
    const std::string& rel = rels[k];
    write_text_atomic(dir + "/" + rel, test_spec_json(t));
    tests.push_back({{"name", t.name}, {"spec", rel}, {"dir", t.name}, {"spec_hash", t.spec_hash}});
    list += rel + "\n";
  }
  write_text_atomic(dir + "/tests.txt", list);
  nlohmann::ordered_json j;
  j["format"] = kPlanFormat;
  j["format_version"] = kFormatVersion;
  j["scenario"] = plan.scenario_name;
  j["quick"] = plan.quick;
  j["scenario_hash"] = plan.scenario_hash;
  j["layout_hash"] = plan.layout_hash;
  j["breccia_version"] = plan.version;
  if (!plan.tests.empty() && plan.tests.front().is_crush) j["test"] = "crush";
  if (!plan.tests.empty() && plan.tests.front().is_oedometer) j["test"] = "oedometer";
  j["tests"] = tests;
  write_text_atomic(manifest, j.dump(2) + "\n");
}

namespace {

// A planned test of plan.json: its entry, then its spec file, which must be
// the one planned and agree with the plan on the campaign and the build.
PlannedTest planned_test(const Plan& p, const OrderedJson& e, std::size_t k, const std::string& dir) {
  const JsonFields f(e, dir + "/plan.json", "tests[" + std::to_string(k) + "].");
  const std::string name = f.string("name"), spec = f.string("spec"), hash = f.string("spec_hash");
  if (const std::string fault = path_name_fault(name); !fault.empty()) f.fail("name", path_name_error("name", name, fault));
  if (spec != "specs/" + name + ".json") f.fail("spec", "\"" + spec + "\" is not specs/" + name + ".json");
  if (f.string("dir") != name) f.fail("dir", "\"" + f.string("dir") + "\" is not the test's name " + name);
  PlannedTest t = read_test_spec(dir + "/" + spec);
  if (t.name != name || t.spec_hash != hash)
    f.fail("spec_hash", "test " + name + ": its spec file " + spec + " is not the one planned (spec hash " +
                            t.spec_hash + ", planned " + hash + ")");
  auto differs = [&](const char* what, const std::string& spec_v, const std::string& plan_v) {
    if (spec_v != plan_v)
      throw std::runtime_error(dir + "/plan.json: " + what + " " + plan_v + " differs from that of spec " + spec +
                               " (" + spec_v + "): the plan was edited or mixed with another (plan again)");
  };
  differs("scenario_hash", t.scenario_hash, p.scenario_hash);
  differs("scenario", t.scenario_name, p.scenario_name);
  differs("quick", t.quick ? "true" : "false", p.quick ? "true" : "false");
  differs("layout_hash", t.layout_hash, p.layout_hash);
  differs("breccia_version", t.version, p.version);
  return t;
}

}  // namespace

Plan read_plan(const std::string& dir) {
  const std::string manifest = dir + "/plan.json";
  const OrderedJson j = read_json_file(manifest, "plan");
  if (!j.is_object() || !j.contains("format") || j["format"] != kPlanFormat)
    throw std::runtime_error(manifest + " is not a breccia plan (written by `breccia plan` or `breccia run`)");
  const JsonFields f(j, manifest);
  if (const std::int64_t v = f.integer("format_version", 0, INT32_MAX); v != kFormatVersion)
    throw std::runtime_error(manifest + ": plan format " + std::to_string(v) + " is not this build's (" +
                             std::to_string(kFormatVersion) + "): plan again");
  Plan p;
  p.scenario_name = f.string("scenario");
  p.quick = f.boolean("quick");
  p.scenario_hash = f.string("scenario_hash");
  p.layout_hash = f.string("layout_hash");
  p.version = f.string("breccia_version");
  const OrderedJson& tests = f.at("tests");
  if (!tests.is_array() || tests.empty()) f.fail("tests", "expected a non-empty array of the planned tests");
  std::set<std::string> seen;
  for (std::size_t k = 0; k < tests.size(); ++k) {
    PlannedTest t = planned_test(p, tests[k], k, dir);
    if (!seen.insert(t.name).second)
      throw std::runtime_error(manifest + ": test " + t.name + " is listed twice (tests[" + std::to_string(k) +
                               "]): the plan was edited (plan again)");
    p.tests.push_back(std::move(t));
  }
  return p;
}

}  // namespace breccia
