#include "app/scenario.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "app/path_name.hpp"
#include "format/file_io.hpp"
#include "geom/split.hpp"
#include "protocol/assembly.hpp"

namespace breccia {
namespace {

// The shortest text that reads back as v: 1 and 1.0000000001 stay apart.
std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// "a string", "an integer"...: what a TOML value is, for messages.
std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

// Reads one table, remembering which keys were used so that an unknown key
// (a typo) is an error rather than silently ignored.
class Table {
 public:
  Table(const toml::table* t, std::string path, const std::string& origin)
      : t_(t), path_(std::move(path)), origin_(origin) {}

  bool present() const { return t_ != nullptr; }
  /// Whether the file sets `key` (it still has to be read to count as used).
  bool has(const char* key) const { return t_ && t_->get(key); }

  double number(const char* key, double def, double lo, double hi, const char* unit) {
    const toml::node* n = find(key);
    if (!n) return def;
    double v;
    if (auto d = n->value<double>()) v = *d;
    else fail(key, "must be a number (" + std::string(unit) + ")", *n);
    if (!std::isfinite(v) || v < lo || v > hi) {
      std::ostringstream os;
      os << "= " << v << " is out of range [" << lo << ", " << hi << "] " << unit;
      fail(key, os.str(), *n);
    }
    return v;
  }
  std::int64_t integer(const char* key, std::int64_t def, std::int64_t lo, std::int64_t hi) {
    const toml::node* n = find(key);
    if (!n) return def;
    // Check the type first: toml++'s value<int64_t>() on a float converts it,
    // which is undefined for values out of range (found by fuzz_scenario).
    if (!n->is_integer()) fail(key, "must be an integer", *n);
    const std::optional<std::int64_t> v = n->as_integer()->get();
    if (*v < lo || *v > hi)
      fail(key, "= " + std::to_string(*v) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", *n);
    return *v;
  }
  bool boolean(const char* key, bool def) {
    const toml::node* n = find(key);
    if (!n) return def;
    if (!n->is_boolean()) fail(key, "must be true or false", *n);
    return *n->value<bool>();
  }
  std::string choice(const char* key, const std::string& def, std::initializer_list<const char*> allowed) {
    const toml::node* n = find(key);
    if (!n) return def;
    auto v = n->value<std::string>();
    std::string list;
    for (const char* a : allowed) {
      if (v && *v == a) return *v;
      list += std::string(list.empty() ? "" : ", ") + '"' + a + '"';
    }
    fail(key, (v ? "= \"" + *v + "\"" : std::string("must be a string")) + "; allowed: " + list, *n);
  }
  std::string string(const char* key, const std::string& def) {
    const toml::node* n = find(key);
    if (!n) return def;
    if (!n->is_string()) fail(key, "must be a string", *n);
    return *n->value<std::string>();
  }
  /// A string that becomes a folder's or file's name (app/path_name.hpp).
  std::string path_name(const char* key, const std::string& def) {
    const std::string v = string(key, def);
    const std::string fault = path_name_fault(v);
    if (fault.empty()) return v;
    const toml::node* n = t_ ? t_->get(key) : nullptr;
    throw ScenarioError((n ? where(*n) : origin_) + ": " + path_name_error(qualified(key), v, fault));
  }
  std::vector<double> numbers(const char* key, const std::vector<double>& def, std::size_t min_len,
                              std::size_t max_len, double lo, double hi, const char* unit) {
    const toml::node* n = find(key);
    if (!n) return def;
    const toml::array* a = n->as_array();
    if (!a || a->size() < min_len || a->size() > max_len)
      fail(key, "must be an array of " + std::to_string(min_len) + " to " + std::to_string(max_len) + " numbers", *n);
    std::vector<double> out;
    for (std::size_t k = 0; k < a->size(); ++k) {
      const toml::node& e = *a->get(k);
      const std::string ek = std::string(key) + "[" + std::to_string(k) + "]";
      const auto v = e.is_number() ? e.value<double>() : std::nullopt;
      if (!v) fail(ek.c_str(), "must be a number (" + std::string(unit) + "), not " + type_name(e), e);
      if (!std::isfinite(*v) || *v < lo || *v > hi) {
        std::ostringstream os;
        os << "= " << *v << " is out of range [" << lo << ", " << hi << "] " << unit;
        fail(ek.c_str(), os.str(), e);
      }
      out.push_back(*v);
    }
    return out;
  }
  std::vector<std::string> strings(const char* key, const std::vector<std::string>& def,
                                   std::initializer_list<const char*> allowed) {
    const toml::node* n = find(key);
    if (!n) return def;
    const toml::array* a = n->as_array();
    if (!a || a->empty()) fail(key, "must be a non-empty array of strings", *n);
    std::vector<std::string> out;
    std::string list;
    for (const char* s : allowed) list += std::string(list.empty() ? "" : ", ") + '"' + s + '"';
    for (std::size_t k = 0; k < a->size(); ++k) {
      const toml::node& e = *a->get(k);
      const std::string ek = std::string(key) + "[" + std::to_string(k) + "]";
      const auto v = e.value<std::string>();
      if (!e.is_string()) fail(ek.c_str(), "must be a string, not " + type_name(e) + "; allowed: " + list, e);
      bool ok = false;
      for (const char* s : allowed) ok = ok || *v == s;
      if (!ok) fail(ek.c_str(), "= \"" + *v + "\"; allowed: " + list, e);
      out.push_back(*v);
    }
    return out;
  }
  Table sub(const char* key) {
    const toml::node* n = find(key);
    if (n && !n->is_table()) fail(key, "must be a table", *n);
    return Table(n ? n->as_table() : nullptr, path_.empty() ? key : path_ + "." + key, origin_);
  }
  /// A value that breaks a rule between keys: names the file, line and key
  /// (the first of `keys` present in the file) with `msg`.
  [[noreturn]] void invalid(std::initializer_list<const char*> keys, const std::string& msg) const {
    for (const char* k : keys)
      if (const toml::node* n = t_ ? t_->get(k) : nullptr) fail(k, msg, *n);
    throw ScenarioError(origin_ + ": " + qualified(*keys.begin()) + " " + msg);
  }
  void finish() const {
    if (!t_) return;
    for (const auto& [k, v] : *t_)
      if (!used_.count(std::string(k.str())))
        throw ScenarioError(where(v) + ": unknown key '" + qualified(std::string(k.str())) + "'");
  }

 private:
  const toml::node* find(const char* key) {
    used_.insert(key);
    return t_ ? t_->get(key) : nullptr;
  }
  std::string qualified(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  std::string where(const toml::node& n) const {
    const auto& s = n.source().begin;
    return origin_ + ":" + std::to_string(s.line) + ":" + std::to_string(s.column);
  }
  [[noreturn]] void fail(const char* key, const std::string& msg, const toml::node& n) const {
    throw ScenarioError(where(n) + ": " + qualified(key) + " " + msg);
  }
  const toml::table* t_;
  std::string path_;
  const std::string& origin_;
  std::set<std::string> used_;
};

// The bond strength law (step/weibull_strength.hpp): off unless
// weibull_modulus is set, which then needs breakage and d0.
void read_strength_law(Table& t, BreakageSpec& b) {
  WeibullStrength& w = b.weibull;
  w.modulus = t.number("weibull_modulus", w.modulus, kWeibullModulusMin, kWeibullModulusMax, "(Weibull modulus m)");
  w.reference_diameter = t.number("weibull_reference_diameter_m", w.reference_diameter, kWeibullDiameterMin,
                                  kWeibullDiameterMax, "m");
  w.size_exponent = t.number("size_exponent", w.size_exponent, 0.0, kSizeExponentMax, "(k: median x (d/d0)^-k)");
  const bool any = t.has("weibull_modulus") || t.has("weibull_reference_diameter_m") || t.has("size_exponent");
  if (any && !b.enabled)
    t.invalid({"weibull_modulus", "weibull_reference_diameter_m", "size_exponent"},
              "needs breakage = true (the law scatters bond strengths)");
  if (!w.on() && (w.reference_diameter != 0.0 || w.size_exponent >= 0.0))
    t.invalid({"weibull_reference_diameter_m", "size_exponent"}, "needs weibull_modulus (the law is off without it)");
  if (w.on() && w.reference_diameter == 0.0)
    t.invalid({"weibull_modulus"}, "needs weibull_reference_diameter_m (m: the grain size whose median factor is 1)");
}

void read_series(Table t, BiaxialSpec& s) {
  if (!t.present()) return;
  s.step.dt = t.number("dt", s.step.dt, kDtMin, kDtMax, "s");  // dt's one range (step/config.hpp)
  s.dt_critical_fraction = t.number("dt_critical_fraction", s.dt_critical_fraction, kDtCriticalFractionMin, 1.0,
                                    "(dt = this x the assembly's critical step)");
  if (t.has("dt") && t.has("dt_critical_fraction"))
    t.invalid({"dt_critical_fraction"}, "and dt are both set: give one (the fraction derives dt)");
  if (t.has("dt")) s.dt_critical_fraction = 0.0;  // a series' own dt replaces a fraction it inherits
  s.step.damp_t = t.number("damping_translational", s.step.damp_t, 0.0, 1e6, "1/s");
  s.step.damp_r = t.number("damping_rotational", s.step.damp_r, 0.0, 1e6, "1/s");
  auto& b = s.breakage;
  b.enabled = t.boolean("breakage", b.enabled);
  b.method = t.choice("split", b.method == SplitMethod::voronoi ? "voronoi" : "chords", {"voronoi", "chords"}) == "voronoi"
                 ? SplitMethod::voronoi : SplitMethod::chords;
  const auto k = t.numbers("subparticles", {double(b.k_min), double(b.k_max)}, 2, 2, 1, kSplitMaxPieces, "");
  b.k_min = static_cast<int>(k[0]);
  b.k_max = static_cast<int>(k[1]);
  if (b.k_min > b.k_max)
    t.invalid({"subparticles"}, "= [" + std::to_string(b.k_min) + ", " + std::to_string(b.k_max) +
                                    "] must be [min, max] with min <= max");
  b.lambda = t.number("lambda", b.lambda, 1e-3, 1e3, "(bond / contact stiffness)");
  b.min_edge_fraction = t.number("min_bond_edge_fraction", b.min_edge_fraction, 0.0, 0.5, "");
  b.width = t.number("bond_width", b.width, 1e-4, 1.0, "(fraction of the shared edge)");
  b.strength.sigma_t = 1e6 * t.number("sigma_t_mpa", b.strength.sigma_t / 1e6, 1e-6, 1e6, "MPa");
  b.strength.sigma_c = 1e6 * t.number("sigma_c_mpa", b.strength.sigma_c / 1e6, 1e-6, 1e6, "MPa");
  b.strength.cohesion = 1e6 * t.number("cohesion_mpa", b.strength.cohesion / 1e6, 0.0, 1e6, "MPa");
  b.strength.mu_b = t.number("mu_b", b.strength.mu_b, 0.0, 100.0, "");
  const double alpha = t.number("strength_scale", 1.0, 1e-3, 1e6, "(Table 2 strengths divided by it)");
  if (alpha != 1.0) apply_strength_scale(s, alpha);
  read_strength_law(t, b);
  t.finish();
}

void read_common(Table& root, BiaxialSpec& s, bool& scale_bonds) {
  Table m = root.sub("material");
  s.material.density = m.number("density", s.material.density, 1e-3, 1e6, "kg/m^3");
  s.material.kn = m.number("kn", s.material.kn, 1.0, 1e15, "N/m");
  s.material.ks = m.number("ks", s.material.ks, 0.0, 1e15, "N/m");
  s.material.mu = m.number("mu", s.material.mu, 0.0, 10.0, "");
  s.stiffness_scale = m.number("contact_stiffness_scale", 1.0, 1e-3, 1e6, "(s_k: kn, ks x s_k)");
  scale_bonds = m.boolean("scale_bond_stiffness", true);
  m.finish();
  Table g = root.sub("generation");
  auto& gen = s.generation;
  gen.count = static_cast<int>(g.integer("count", gen.count, 1, 2000000));
  const auto v = g.numbers("vertices", {double(gen.min_vertices), double(gen.max_vertices)}, 2, 2, 3, 16, "");
  gen.min_vertices = static_cast<int>(v[0]);
  gen.max_vertices = static_cast<int>(v[1]);
  if (gen.min_vertices > gen.max_vertices)
    g.invalid({"vertices"}, "= [" + std::to_string(gen.min_vertices) + ", " + std::to_string(gen.max_vertices) +
                                "] must be [min, max] with min <= max");
  const auto d = g.numbers("diameter_m", {gen.d_min, gen.d_max}, 2, 2, 1e-6, 1e3, "m");
  gen.d_min = d[0];
  gen.d_max = d[1];
  if (gen.d_min > gen.d_max) {
    std::ostringstream os;
    os << "= [" << gen.d_min << ", " << gen.d_max << "] must be [min, max] with min <= max (m)";
    g.invalid({"diameter_m"}, os.str());
  }
  gen.log_uniform = g.choice("gradation", gen.log_uniform ? "log_uniform" : "uniform", {"uniform", "log_uniform"}) == "log_uniform";
  gen.region = g.choice("region", gen.region == Region::circle ? "circle" : "box", {"circle", "box"}) == "circle"
                   ? Region::circle : Region::box;
  gen.seed = static_cast<std::uint64_t>(g.integer("seed", static_cast<std::int64_t>(gen.seed), 0, INT64_MAX));
  g.finish();
  Table b = root.sub("boundary");
  auto& bd = s.boundary;
  bd.kind = b.choice("kind", bd.kind == BoundaryKind::flexible ? "flexible" : "walls", {"flexible", "walls"}) == "flexible"
                ? BoundaryKind::flexible : BoundaryKind::walls;
  bd.wall_friction = b.number("wall_friction", bd.wall_friction, 0.0, 10.0, "");
  bd.servo_alpha = b.number("servo_alpha", bd.servo_alpha, 1e-6, 1.0, "");
  bd.servo_integral = b.number("servo_integral", bd.servo_integral, 0.0, 1e6, "1/s");
  bd.max_wall_speed = b.number("max_wall_speed", bd.max_wall_speed, 1e-9, 1e3, "m/s");
  bd.perimeter_sectors = static_cast<int>(b.integer("perimeter_sectors", bd.perimeter_sectors, 0, 1000000));
  bd.redetect_every = static_cast<int>(b.integer("redetect_every", bd.redetect_every, 0, 1000000000));
  b.finish();
  Table c = root.sub("compaction");
  s.compaction.tolerance = c.number("tolerance", s.compaction.tolerance, 1e-6, 0.5, "");
  s.compaction.balance = c.number("balance", s.compaction.balance, 1e-9, 1.0, "");
  s.compaction.min_steps = c.integer("min_steps", s.compaction.min_steps, 0, INT64_MAX / 2);
  s.compaction.max_steps = c.integer("max_steps", s.compaction.max_steps, 1, INT64_MAX / 2);
  s.compaction.friction = c.number("friction", s.compaction.friction, -1.0, 10.0, "(-1: the material's mu)");
  if (s.compaction.max_steps < s.compaction.min_steps)
    c.invalid({"max_steps", "min_steps"}, "= " + std::to_string(s.compaction.max_steps) + " is below min_steps = " +
                                              std::to_string(s.compaction.min_steps) + " (max_steps must be >= min_steps)");
  c.finish();
  Table sh = root.sub("shear");
  s.shear.strain_rate = sh.number("strain_rate", s.shear.strain_rate, 1e-9, 10.0, "1/s");
  s.shear.final_strain = sh.number("final_strain", s.shear.final_strain, 1e-6, 0.5, "");
  sh.finish();
  Table sim = root.sub("simulation");
  const auto gv = sim.numbers("gravity", {s.step.gravity.x, s.step.gravity.y}, 2, 2, -1e4, 1e4, "m/s^2");
  s.step.gravity = {gv[0], gv[1]};
  s.step.threads = static_cast<int>(sim.integer("threads", s.step.threads, 1, 1024));
  const std::string simd = sim.choice("simd", "auto", {"auto", "scalar", "avx2", "avx512"});
  s.step.simd = simd == "scalar" ? SimdLevel::scalar : simd == "avx2" ? SimdLevel::avx2
              : simd == "avx512" ? SimdLevel::avx512 : SimdLevel::automatic;
  s.step.law = sim.choice("contact_law", "area_depth", {"area_depth", "energy_conserving"}) == "area_depth"
                   ? ContactLaw::area_depth : ContactLaw::energy_conserving;
  s.step.skin = sim.number("skin_m", s.step.skin, 0.0, 1e3, "m");
  sim.finish();
  Table o = root.sub("output");
  s.output_every = o.integer("every_steps", s.output_every, 0, INT64_MAX / 2);
  o.finish();
}

// test = "crush": the [crush] table. The biaxial test's own keys do not
// apply, so a file that gives them is refused rather than half obeyed.
void read_crush(Table& root, Table& camp, Scenario& sc) {
  for (const char* k : {"series", "sigma3_mpa", "stages", "seeds"})
    if (camp.has(k)) camp.invalid({k}, "does not apply to test = \"crush\" (the grains are [crush] keys)");
  for (const char* k : {"compaction", "shear", "boundary", "output"})
    if (root.has(k)) root.invalid({k}, "does not apply to test = \"crush\" (the platens are [crush] keys)");
  Table c = root.sub("crush");
  CrushCampaign& cc = sc.crush;
  const std::string ser = c.choice("series", "B", {"A", "B", "B-inf"});
  if (ser != "B")
    c.invalid({"series"}, "= \"" + ser + "\": " +
                              (ser == "A" ? "series A has no breakage" : "the bonds of B-inf never break") +
                              ": a crush needs breakable bonds (\"B\")");
  cc.diameters = c.numbers("diameters_m", cc.diameters, 1, 16, 1e-4, 1e3, "m");
  for (std::size_t k = 1; k < cc.diameters.size(); ++k)
    if (!(cc.diameters[k] > cc.diameters[k - 1]))
      c.invalid({"diameters_m"}, "must increase (one size each, the smallest first)");
  cc.grains = static_cast<int>(c.integer("grains", cc.grains, 1, 10000));
  CrushSettings& st = cc.settings;
  st.platen_speed = c.number("platen_speed_m_s", st.platen_speed, 0.0, 1e3, "m/s (0: the quasi-static rule)");
  st.speed_fraction = c.number("speed_fraction", st.speed_fraction, 1e-6, 1.0, "(impact stress / sigma_t)");
  st.platen_friction = c.number("platen_friction", st.platen_friction, 0.0, 10.0, "");
  st.force_drop = c.number("force_drop", st.force_drop, 0.01, 0.99, "(fraction of the peak force)");
  st.split_fraction = c.number("split_fraction", st.split_fraction, 0.01, 1.0, "(of the grain's area)");
  st.max_displacement = c.number("max_displacement", st.max_displacement, 1e-4, 0.9, "(fraction of d)");
  st.dt_fraction = c.number("dt_fraction", st.dt_fraction, 1e-3, 1.0, "(of the critical step)");
  st.sample_every = c.integer("sample_every", st.sample_every, 0, INT64_MAX / 2);
  st.random_orientation = c.choice("orientation", st.random_orientation ? "random" : "rest", {"rest", "random"}) ==
                          "random";
  c.finish();
}

// test = "oedometer": the [oedometer] table, the stages as a list or as
// start, end and stages per doubling. The shearing keys do not apply.
void read_oedometer(Table& root, Table& camp, Scenario& sc) {
  for (const char* k : {"sigma3_mpa", "stages"})
    if (camp.has(k)) camp.invalid({k}, "does not apply to test = \"oedometer\" (its stresses are [oedometer] keys)");
  for (const char* k : {"shear", "output"})
    if (root.has(k)) root.invalid({k}, "does not apply to test = \"oedometer\" (it has no shearing stage)");
  Table o = root.sub("oedometer");
  OedometerSettings& st = sc.oedometer;
  const bool list = o.has("stresses_mpa");
  if (list && (o.has("stress_start_mpa") || o.has("stress_end_mpa") || o.has("stages_per_doubling")))
    o.invalid({"stress_start_mpa", "stress_end_mpa", "stages_per_doubling"},
              "and stresses_mpa are both set: give the list, or its start, end and stages per doubling");
  std::vector<double> mpa = o.numbers("stresses_mpa", {}, 2, 1000, 1e-6, 1e5, "MPa");
  for (std::size_t k = 1; k < mpa.size(); ++k)
    if (!(mpa[k] > mpa[k - 1]))
      o.invalid({"stresses_mpa"}, "must rise: stage " + std::to_string(k + 1) + " (" + shortest(mpa[k]) +
                                      " MPa) is not above the one before it (" + shortest(mpa[k - 1]) + " MPa)");
  const double start = o.number("stress_start_mpa", 0.25, 1e-6, 1e5, "MPa");
  const double end = o.number("stress_end_mpa", 64.0, 1e-6, 1e5, "MPa");
  const int per = static_cast<int>(o.integer("stages_per_doubling", 2, 1, 16));
  if (!list && !(end > start))
    o.invalid({"stress_end_mpa", "stress_start_mpa"}, "= " + shortest(end) + " must be above stress_start_mpa = " +
                                                        shortest(start) + " (the stages rise)");
  if (!list && std::log2(end / start) * per > 1000)
    o.invalid({"stages_per_doubling", "stress_end_mpa"}, "makes more than 1000 stages");
  if (list)
    for (double& v : mpa) v *= 1e6;  // Pa from here on
  st.stresses = list ? std::move(mpa) : log_stage_stresses(1e6 * start, 1e6 * end, per);
  const double unload = o.number("unload_to_mpa", 0.0, 0.0, 1e5, "MPa (0: the first stage)");
  if (unload != 0.0 && !(unload * 1e6 >= st.stresses.front() && unload * 1e6 < st.stresses.back()))
    o.invalid({"unload_to_mpa"}, "= " + shortest(unload) + " must be 0 (the first stage) or from the first stage " +
                                     "up to below the last (MPa)");
  st.unload_to = unload * 1e6;
  st.tolerance = o.number("tolerance", st.tolerance, 1e-6, 0.5, "(|sigma_v - target| / target)");
  st.balance = o.number("balance", st.balance, 1e-9, 1.0, "(mean unbalanced force / mean contact force)");
  st.min_stage_steps = o.integer("min_stage_steps", st.min_stage_steps, 0, INT64_MAX / 2);
  st.max_stage_steps = o.integer("max_stage_steps", st.max_stage_steps, 1, INT64_MAX / 2);
  if (st.max_stage_steps < st.min_stage_steps)
    o.invalid({"max_stage_steps", "min_stage_steps"}, "= " + std::to_string(st.max_stage_steps) +
                                                          " is below min_stage_steps = " +
                                                          std::to_string(st.min_stage_steps));
  st.sieves = static_cast<int>(o.integer("sieves", st.sieves, 4, 200));
  o.finish();
}

// What the oedometer's box cannot do: a flexible boundary, gravity.
void check_oedometer_common(Table& root, const BiaxialSpec& s) {
  if (s.boundary.kind != BoundaryKind::walls)
    root.sub("boundary").invalid({"kind"}, "= \"flexible\": an oedometer's box is four rigid walls (\"walls\")");
  if (s.step.gravity.x != 0.0 || s.step.gravity.y != 0.0)
    root.sub("simulation").invalid({"gravity"}, "is not supported by the oedometer (its stresses are the walls', "
                                                "without self-weight): give [0, 0] or leave it out");
}

// A crush campaign's grains must be able to split: breakage on, two cells or more.
void check_crush_series(Table b, const BiaxialSpec& s) {
  for (const char* k : {"dt", "dt_critical_fraction"})
    if (b.has(k)) b.invalid({k}, "does not apply to a crush: crush.dt_fraction sets dt from the grain's critical step");
  if (!s.breakage.enabled)
    b.invalid({"breakage"}, "= false: a crush campaign needs breakage (its grains must be able to split)");
  if (s.breakage.k_min < 2)
    b.invalid({"subparticles"}, "= [" + std::to_string(s.breakage.k_min) + ", " + std::to_string(s.breakage.k_max) +
                                    "]: a crush needs at least 2 cells per grain (one cell cannot split)");
}

}  // namespace

const BiaxialSpec& Scenario::series_spec(char which) const {
  return which == 'B' ? series_b : which == 'I' ? series_binf : series_a;
}

BiaxialSpec Scenario::test_spec(char which, double sigma3, int seed_index) const {
  BiaxialSpec s = series_spec(which);
  s.compaction.sigma3 = sigma3 * 1e6;
  s.generation.seed += static_cast<std::uint64_t>(seed_index);
  s.name = test_name(which, sigma3, seed_index, seeds > 1 || first_seed > 0);
  return with_derived_time_step(std::move(s));  // the dt the test runs, for its plan
}

std::string sigma3_label(double sigma3_mpa) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%gMPa", sigma3_mpa);
  return buf;
}

std::string test_name(char series, double sigma3_mpa, int seed_index, bool numbered) {
  std::string n = std::string(series_name(series)) + "_" + sigma3_label(sigma3_mpa);
  return numbered ? n + "_s" + std::to_string(seed_index + 1) : n;
}


std::string repeated_series(const std::vector<char>& series) {
  for (std::size_t i = 0; i < series.size(); ++i)
    for (std::size_t j = i + 1; j < series.size(); ++j)
      if (series[i] == series[j])
        return std::string("\"") + series_name(series[i]) + "\" is given twice (each series once)";
  return {};
}

std::string sigma3_clash(const std::vector<double>& sigma3_mpa) {
  for (std::size_t i = 0; i < sigma3_mpa.size(); ++i)
    for (std::size_t j = i + 1; j < sigma3_mpa.size(); ++j) {
      const double a = sigma3_mpa[i], b = sigma3_mpa[j];
      if (a == b) return shortest(a) + " is given twice (each confining pressure once)";
      if (sigma3_label(a) == sigma3_label(b))
        return shortest(a) + " and " + shortest(b) + " make one test name (\"" + sigma3_label(a) +
               "\"): give pressures that differ within 6 significant digits";
    }
  return {};
}

namespace {

// [campaign]: which tests, and how each runs.
void read_campaign(Table camp, Scenario& sc) {
  std::vector<std::string> ser;
  for (char c : sc.series) ser.emplace_back(series_name(c));
  ser = camp.strings("series", ser, {"A", "B", "B-inf"});
  sc.series.clear();
  for (const auto& x : ser) sc.series.push_back(series_code(x));
  // Each test has a folder of its own name: two of one name would share it.
  if (const std::string why = repeated_series(sc.series); !why.empty()) {
    std::string list;
    for (const auto& x : ser) list += (list.empty() ? "\"" : ", \"") + x + "\"";
    camp.invalid({"series"}, "= [" + list + "]: " + why);
  }
  sc.seeds = static_cast<int>(camp.integer("seeds", 1, 1, 1000));
  sc.sigma3_mpa = camp.numbers("sigma3_mpa", sc.sigma3_mpa, 1, 64, 1e-6, 1e4, "MPa");
  if (const std::string why = sigma3_clash(sc.sigma3_mpa); !why.empty()) {
    std::string list;
    for (const double v : sc.sigma3_mpa) list += (list.empty() ? "" : ", ") + shortest(v);
    camp.invalid({"sigma3_mpa"}, "= [" + list + "]: " + why);
  }
  // A test compacts, then may shear: the two sequences there are.
  const auto st = camp.strings("stages", {"compaction", "shear"}, {"compaction", "shear"});
  const bool compaction_only = st == std::vector<std::string>{"compaction"};
  if (!compaction_only && st != std::vector<std::string>{"compaction", "shear"})
    camp.invalid({"stages"}, "must be [\"compaction\"] or [\"compaction\", \"shear\"]");
  sc.shear = !compaction_only;
  sc.checkpoint_every = camp.integer("checkpoint_every", 0, 0, INT64_MAX / 2);
  camp.finish();
}

}  // namespace

Scenario parse_scenario(std::string_view text, const std::string& origin) {
  toml::table root;
  try {
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    const auto& s = e.source().begin;
    throw ScenarioError(origin + ":" + std::to_string(s.line) + ":" + std::to_string(s.column) + ": " +
                        std::string(e.description()));
  }
  Scenario sc;
  Table r(&root, "", origin);
  sc.name = r.path_name("name", sc.name);
  const std::string kind = r.choice("test", "biaxial", {"biaxial", "crush", "oedometer"});
  sc.test = kind == "crush" ? TestKind::crush : kind == "oedometer" ? TestKind::oedometer : TestKind::biaxial;
  Table camp = r.sub("campaign");
  if (sc.test == TestKind::crush) read_crush(r, camp, sc);
  else if (r.has("crush")) r.invalid({"crush"}, "applies only to test = \"crush\"");
  if (sc.test == TestKind::oedometer) read_oedometer(r, camp, sc);
  else if (r.has("oedometer")) r.invalid({"oedometer"}, "applies only to test = \"oedometer\"");
  read_campaign(camp, sc);
  BiaxialSpec base;
  read_common(r, base, sc.scale_bonds);
  if (sc.test == TestKind::oedometer) check_oedometer_common(r, base);
  sc.series_a = base;
  sc.series_b = paper_spec('B', 1e6);
  {
    // Series B starts from the common keys too, with the paper's B values for
    // what only a series sets (dt, damping, breakage).
    BiaxialSpec b = base;
    b.step.dt = sc.series_b.step.dt;
    b.step.damp_t = sc.series_b.step.damp_t;
    b.step.damp_r = sc.series_b.step.damp_r;
    b.breakage.enabled = true;
    sc.series_b = b;
  }
  Table series = r.sub("series");
  read_series(series.sub("A"), sc.series_a);
  read_series(series.sub("B"), sc.series_b);
  // B-inf is B (its own keys on top) with bonds that never break.
  sc.series_binf = sc.series_b;
  read_series(series.sub("B-inf"), sc.series_binf);
  make_unbreakable(sc.series_binf);
  if (sc.test == TestKind::crush) check_crush_series(series.sub("B"), sc.series_b);
  series.finish();
  r.finish();
  // The stiffness scale acts on the values as tabled (dt and damping of each
  // series included), so it is applied once everything is read.
  sc.stiffness_scale = base.stiffness_scale;
  for (BiaxialSpec* s : {&sc.series_a, &sc.series_b, &sc.series_binf}) {
    s->stiffness_scale = 1.0;
    if (sc.stiffness_scale != 1.0) apply_stiffness_scale(*s, sc.stiffness_scale, sc.scale_bonds);
  }
  return sc;
}

std::string read_scenario_text(const std::string& path) {
  const std::vector<std::uint8_t> b = read_file(path, kMaxScenarioBytes, "scenario");
  std::string text(b.begin(), b.end());
  // Every key is optional, but a file with none (empty, or blank lines and
  // comments only) is a mistake more often than a wish for the paper's campaign.
  std::istringstream lines(text);
  bool any = false;
  for (std::string l; !any && std::getline(lines, l);) {
    const auto at = l.find_first_not_of(" \t\r");
    any = at != std::string::npos && l[at] != '#';
  }
  if (!any)
    throw FileError(path + ": sets no key (an empty scenario); `breccia run` without a file runs the embedded "
                    "paper campaign");
  return text;
}

Scenario load_scenario(const std::string& path) {
  std::string text;
  try {
    text = read_scenario_text(path);
  } catch (const FileError& e) {
    throw ScenarioError(e.what());
  }
  return parse_scenario(text, path);
}

Scenario paper_scenario() { return parse_scenario(paper_scenario_toml(), "<embedded paper.toml>"); }
Scenario paper_literal_scenario() {
  return parse_scenario(paper_literal_scenario_toml(), "<embedded paper_literal.toml>");
}

namespace {

// The oedometer's quick run: fewer grains, one stage per doubling of the
// first stress up to 16 x it, shorter and looser stages.
void make_quick_oedometer(Scenario& q) {
  OedometerSettings& o = q.oedometer;
  std::vector<double> st;
  for (const double v : o.stresses)
    if (v <= 16.0 * o.stresses.front() && (st.empty() || v >= 1.999999 * st.back())) st.push_back(v);
  if (st.size() < 2) st.assign(o.stresses.begin(), o.stresses.begin() + 2);
  o.stresses = st;
  if (!(o.unload_to < st.back())) o.unload_to = 0.0;
  o.max_stage_steps = std::min<std::int64_t>(o.max_stage_steps, 20000);
  o.min_stage_steps = std::min(o.min_stage_steps, o.max_stage_steps);
  o.tolerance = std::max(o.tolerance, 0.03);
  o.balance = std::max(o.balance, 0.05);
  for (BiaxialSpec* s : {&q.series_a, &q.series_b, &q.series_binf}) {
    s->generation.count = std::min(s->generation.count, 40);
    s->compaction.min_steps = std::min<std::int64_t>(s->compaction.min_steps, 500);
    s->compaction.max_steps = std::min<std::int64_t>(s->compaction.max_steps, 120000);
    s->compaction.tolerance = std::max(s->compaction.tolerance, 0.03);
    s->compaction.balance = std::max(s->compaction.balance, 0.05);
  }
  q.quick = true;
}

}  // namespace

Scenario quick_scenario(const Scenario& full) {
  Scenario q = full;
  q.name = full.name + "-quick";
  if (q.test == TestKind::oedometer) {
    make_quick_oedometer(q);
    return q;
  }
  if (q.test == TestKind::crush) {
    // The same grains, fewer of each size: crushing breaks bonds by itself.
    q.crush.grains = std::min(q.crush.grains, 8);
    q.quick = true;
    return q;
  }
  for (BiaxialSpec* s : {&q.series_a, &q.series_b, &q.series_binf}) {
    s->generation.count = std::min(s->generation.count, 60);
    s->shear.strain_rate *= 4.0;  // still slow against the sample's ~1 s relaxation
    s->shear.final_strain = std::min(s->shear.final_strain, 0.05);
    s->compaction.min_steps = std::min<std::int64_t>(s->compaction.min_steps, 500);
    // dt / sqrt(s_k) needs sqrt(s_k) times the steps for the same compaction.
    s->compaction.max_steps = std::min<std::int64_t>(
        s->compaction.max_steps, std::llround(15000.0 * std::max(1.0, std::sqrt(s->stiffness_scale))));
    s->compaction.tolerance = std::max(s->compaction.tolerance, 0.03);
    s->compaction.balance = std::max(s->compaction.balance, 0.05);
    // Weaker bonds so that a 5 % strain smoke test exercises breakage at all;
    // the full campaign keeps Table 2's strengths (docs/validation.md).
    // (Only Table 2's own strengths: a calibrated strength scale already
    // makes bonds break.)
    if (!s->breakage.unbreakable && s->breakage.strength_scale == 1.0) {
      s->breakage.strength.sigma_t *= 0.05;
      s->breakage.strength.sigma_c *= 0.05;
      s->breakage.strength.cohesion *= 0.05;
    }
  }
  q.quick = true;
  return q;
}

}  // namespace breccia
