// C API, oedometer compression: the oedometer def, oedometer worlds made from
// a scenario's series, their status and finished stages. An oedometer world
// steps as run_oedometer_test does (the same spec through the same blob), so
// the same unit gives the same state hash as `breccia run --test`.
#include <cstring>
#include <string>
#include <vector>

#include "internal.hpp"
#include "app/oedometer_plan.hpp"
#include "app/scenario.hpp"
#include "format/oedometer_blob.hpp"

using namespace breccia;
using namespace breccia::capi;

namespace breccia::capi {

void install_oedometer(brc_world* h, std::unique_ptr<OedometerTest> t) {
  h->oedo = std::move(t);
  h->test.reset();
  h->crush.reset();
  h->w = World{};
  h->shear = true;
  h->dt_checked = false;
  h->failed.clear();
}

}  // namespace breccia::capi

namespace {

// The scenario keys' bound on a stress (1e5 MPa), Pa.
constexpr double kMaxStress = 1e11;
constexpr std::int32_t kMaxStages = 1000;

const OedometerTest& oedometer_of(const brc_world* h) {
  if (!h->oedo)
    fail(BRC_STATE_ERROR,
         "not an oedometer world (make one with brc_world_create_oedometer, or load an oedometer's checkpoint)");
  return *h->oedo;
}

const Scenario& oedometer_scenario(const brc_scenario* token) {
  const Scenario& sc = scenario_of(token);
  if (sc.test != TestKind::oedometer)
    fail(BRC_STATE_ERROR, "not an oedometer scenario (test = \"oedometer\"): fill a def with "
                          "brc_oedometer_def_default and pass the stresses");
  return sc;
}

// The def's fields, named, in the ranges of the scenario's [oedometer] keys.
void check_def(const brc_oedometer_def& d) {
  if (d.cookie != kCookieOedometer)
    fail(BRC_INVALID_ARGUMENT, "def not initialised (fill it with brc_oedometer_def_default first)");
  if (!(d.unload_to >= 0.0 && d.unload_to <= kMaxStress))
    fail(BRC_INVALID_ARGUMENT, "def.unload_to must be 0 (the first stage) or a stress in Pa (got " +
                                   num(d.unload_to) + ")");
  if (!(d.tolerance > 0.0 && d.tolerance <= 0.5))
    fail(BRC_INVALID_ARGUMENT, "def.tolerance must be in (0, 0.5] (got " + num(d.tolerance) + ")");
  if (!(d.balance > 0.0 && d.balance <= 1.0))
    fail(BRC_INVALID_ARGUMENT, "def.balance must be in (0, 1] (got " + num(d.balance) + ")");
  if (d.min_stage_steps < 0 || d.min_stage_steps > INT64_MAX / 2)
    fail(BRC_INVALID_ARGUMENT,
         "def.min_stage_steps must be in [0, 2^62] (got " + std::to_string(d.min_stage_steps) + ")");
  if (d.max_stage_steps < std::max<std::int64_t>(1, d.min_stage_steps) || d.max_stage_steps > INT64_MAX / 2)
    fail(BRC_INVALID_ARGUMENT, "def.max_stage_steps must be in [max(1, def.min_stage_steps), 2^62] (got " +
                                   std::to_string(d.max_stage_steps) + ")");
  if (d.sieves < 4 || d.sieves > 200)
    fail(BRC_INVALID_ARGUMENT, "def.sieves must be in [4, 200] (got " + std::to_string(d.sieves) + ")");
  if (d.series != 'A' && d.series != 'B' && d.series != 'I')
    fail(BRC_INVALID_ARGUMENT, "def.series must be 'A', 'B' or 'I' (got " + std::to_string(d.series) + ")");
  if (d.seed_index < 0)
    fail(BRC_INVALID_ARGUMENT, "def.seed_index must be >= 0 (got " + std::to_string(d.seed_index) + ")");
}

// The caller's stresses, or the scenario's list (NULL with a count of 0).
std::vector<double> stresses_of(const Scenario& sc, const double* stresses, std::int32_t count) {
  if (stresses == nullptr && count == 0) {
    if (sc.test != TestKind::oedometer)
      fail(BRC_INVALID_ARGUMENT, "stresses is NULL and the scenario is not an oedometer one (test = \"oedometer\"): "
                                 "pass the loading stresses");
    return sc.oedometer.stresses;
  }
  need(stresses, "stresses");
  if (count < 2 || count > kMaxStages)
    fail(BRC_INVALID_ARGUMENT, "stress_count must be in [2, " + std::to_string(kMaxStages) + "] (got " +
                                   std::to_string(count) + ")");
  std::vector<double> s(stresses, stresses + count);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const std::string at = "stresses[" + std::to_string(k) + "]";
    if (!(s[k] > 0.0 && s[k] <= kMaxStress))
      fail(BRC_INVALID_ARGUMENT, at + " must be in (0, 1e11] Pa (got " + num(s[k]) + ")");
    if (k > 0 && !(s[k] > s[k - 1]))
      fail(BRC_INVALID_ARGUMENT, "stresses must rise: " + at + " = " + num(s[k]) + " Pa is not above stresses[" +
                                     std::to_string(k - 1) + "] = " + num(s[k - 1]) + " Pa");
  }
  return s;
}

OedometerSettings settings_of(const brc_oedometer_def& d, std::vector<double> stresses) {
  OedometerSettings o;
  o.stresses = std::move(stresses);
  o.unload_to = d.unload_to;
  o.tolerance = d.tolerance;
  o.balance = d.balance;
  o.min_stage_steps = d.min_stage_steps;
  o.max_stage_steps = d.max_stage_steps;
  o.sieves = d.sieves;
  return o;
}

void fill_def(brc_oedometer_def& d, const OedometerSettings& o) {
  d.unload_to = o.unload_to;
  d.tolerance = o.tolerance;
  d.balance = o.balance;
  d.min_stage_steps = o.min_stage_steps;
  d.max_stage_steps = o.max_stage_steps;
  d.sieves = o.sieves;
}

// The planned unit's spec (oedometer_test_spec) with the def's settings,
// through the blob as make_oedometer_plan sends it to `run --test`.
OedometerSpec spec_of(const Scenario& sc, const brc_oedometer_def& d, std::vector<double> stresses,
                      std::int32_t threads) {
  const std::vector<double>& s = stresses;
  if (d.unload_to != 0.0 && !(d.unload_to >= s.front() && d.unload_to < s.back()))
    fail(BRC_INVALID_ARGUMENT, "def.unload_to = " + num(d.unload_to) + " Pa must be 0 (the first stage) or from "
                                   "the first stress up to below the last");
  OedometerSpec spec = oedometer_test_spec(sc, static_cast<char>(d.series), d.seed_index);
  spec.settings = settings_of(d, std::move(stresses));
  spec.base.step.threads = threads;
  try {
    validate_oedometer_spec(spec);
  } catch (const std::invalid_argument& e) {
    fail(BRC_INVALID_ARGUMENT, std::string("def.series '") + static_cast<char>(d.series) +
                                   "' of the scenario cannot run in an oedometer: " + e.what());
  }
  OedometerSpec planned = decode_oedometer(encode_oedometer({spec, OedometerState{}})).spec;
  planned.base.step.threads = threads;
  return planned;
}

char series_of(const OedometerSpec& s) {
  return s.base.breakage.unbreakable ? 'I' : s.base.breakage.enabled ? 'B' : 'A';
}

void fill_stage(brc_oedometer_stage& o, const OedometerRecord& r) {
  std::memset(&o, 0, sizeof o);
  o.stage = r.stage;
  o.unloading = r.unloading ? 1 : 0;
  o.balanced = r.balanced ? 1 : 0;
  o.bonds_broken = r.bonds_broken;
  o.fragments = r.fragments;
  o.stage_steps = r.steps;
  o.step = r.step;
  o.target = r.target;
  o.sigma_v = r.sigma_v;
  o.sigma_v_bottom = r.sigma_v_bottom;
  o.sigma_h = r.sigma_h;
  o.k0 = r.k0;
  o.void_ratio = r.void_ratio;
  o.porosity = r.porosity;
  o.width = r.width;
  o.height = r.height;
  o.hardin_br = r.hardin_br;
  o.einav_br = r.einav_br;
  o.fractal_dimension = r.fractal_dimension;
  o.unbalanced = r.unbalanced;
}

}  // namespace

extern "C" {

brc_status brc_oedometer_def_default(brc_oedometer_def* def) {
  const char* const api = __func__;
  return guarded(api, [&] {
    need(def, "def");
    std::memset(def, 0, sizeof *def);
    fill_def(*def, OedometerSettings{});
    def->series = 'B';
    def->cookie = kCookieOedometer;
  });
}

brc_status brc_scenario_get_oedometer_def(const brc_scenario* scenario, int32_t index, brc_oedometer_def* out) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const Scenario& sc = oedometer_scenario(scenario);
    need(out, "out");
    id_ok(index, static_cast<std::int64_t>(sc.series.size()) * sc.seeds, "unit index");
    brc_oedometer_def d;
    std::memset(&d, 0, sizeof d);
    fill_def(d, sc.oedometer);
    d.series = sc.series[static_cast<std::size_t>(index / sc.seeds)];
    d.seed_index = sc.first_seed + index % sc.seeds;
    d.cookie = kCookieOedometer;
    *out = d;
  });
}

brc_status brc_scenario_get_oedometer_stresses(const brc_scenario* scenario, int32_t capacity, double* stresses,
                                               int32_t* count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const std::vector<double>& s = oedometer_scenario(scenario).oedometer.stresses;
    if (!sized(static_cast<std::int64_t>(s.size()), capacity, stresses != nullptr, count, "stresses")) return;
    std::memcpy(stresses, s.data(), s.size() * sizeof(double));
  });
}

brc_status brc_world_create_oedometer_abi(int32_t abi_version, const brc_scenario* scenario,
                                          const brc_oedometer_def* def, const double* stresses, int32_t stress_count,
                                          int32_t threads, brc_world** out_world) {
  const char* const api = "brc_world_create_oedometer";  // the name callers write (the inline wrapper)
  return guarded(api, [&] {
    need(out_world, "out_world");
    *out_world = nullptr;
    abi_ok(abi_version);
    const Scenario& sc = scenario_of(scenario);
    need(def, "def");
    check_def(*def);
    std::vector<double> s = stresses_of(sc, stresses, stress_count);
    if (threads < 1 || threads > 1024)
      fail(BRC_INVALID_ARGUMENT, "threads must be in 1..1024 (got " + std::to_string(threads) + ")");
    auto t = std::make_unique<OedometerTest>(spec_of(sc, *def, std::move(s), threads));
    auto h = std::make_unique<brc_world>();
    install_oedometer(h.get(), std::move(t));
    *out_world = registry_add(h.get());
    h.release();
  });
}

brc_status brc_world_get_oedometer_status(const brc_world* world, brc_oedometer_status* out) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    need(out, "out");
    const OedometerTest& t = oedometer_of(h);
    const OedometerState& st = t.state();
    const World& w = t.world();
    brc_oedometer_status r;
    std::memset(&r, 0, sizeof r);
    r.done = t.done() ? 1 : 0;
    r.stage = st.stage;
    r.stages = static_cast<std::int32_t>(t.targets().size());
    r.unloading = st.stage >= static_cast<int>(t.spec().settings.stresses.size()) ? 1 : 0;
    r.last_balanced = st.records.empty() ? -1 : st.records.back().balanced ? 1 : 0;
    for (const OedometerRecord& x : st.records) r.stages_capped += !x.balanced;
    r.series = series_of(t.spec());
    r.seed_index = t.spec().seed_index;
    // The sample now, measured as a stage's end records it.
    const OedometerRecord now = t.measure();
    r.bonds_broken = now.bonds_broken;
    r.fragments = now.fragments;
    r.stage_steps = st.stage_steps;
    r.step = w.step;
    r.target = now.target;
    r.sigma_v = now.sigma_v;
    r.sigma_v_bottom = now.sigma_v_bottom;
    r.sigma_h = now.sigma_h;
    r.k0 = now.k0;
    r.void_ratio = now.void_ratio;
    r.porosity = now.porosity;
    r.width = now.width;
    r.height = now.height;
    r.unbalanced = now.unbalanced;
    r.progress = t.progress();
    r.dt = w.config.dt;
    *out = r;
  });
}

brc_status brc_world_get_oedometer_stages(const brc_world* world, int32_t capacity, brc_oedometer_stage* stages,
                                          int32_t* count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const auto& rec = oedometer_of(live(world)).state().records;
    if (!sized(static_cast<std::int64_t>(rec.size()), capacity, stages != nullptr, count, "stages")) return;
    for (std::size_t k = 0; k < rec.size(); ++k) fill_stage(stages[k], rec[k]);
  });
}

}  // extern "C"
