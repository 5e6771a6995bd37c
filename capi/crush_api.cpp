// C API, single-grain crushing: the crush def, crush worlds made from a
// scenario's series, their status and force-displacement curve, and the
// fragments' sizes. A crush world steps as run_crush_test does (its curve
// points are curve.csv's rows), so the same grain gives the same state hash.
#include <cstdio>
#include <cstring>
#include <string>

#include "internal.hpp"
#include "app/crush_plan.hpp"
#include "app/crush_run.hpp"
#include "app/scenario.hpp"
#include "measure/fragments.hpp"
#include "measure/sample.hpp"

using namespace breccia;
using namespace breccia::capi;

namespace breccia::capi {

void install_crush(brc_world* h, std::unique_ptr<CrushTest> t) {
  h->crush = std::move(t);
  h->test.reset();
  h->oedo.reset();
  h->w = World{};
  h->curve = {};
  h->curve.every = crush_sample_every(*h->crush);
  h->shear = true;
  h->dt_checked = false;
  h->failed.clear();
}

void crush_step(brc_world* h) {
  CrushTest& t = *h->crush;
  const World& w = t.world();
  auto point = [&] {
    h->curve.displacement.push_back(t.displacement());
    h->curve.force.push_back(t.force());
  };
  // (The break test reads the state, so a resumed crush has the same points.)
  const bool broke = !w.breaks.empty() && w.breaks.back().step + 1 == w.step;
  if (t.state().steps % h->curve.every == 0 || broke) point();
  t.step();
  if (t.done()) point();  // the end, as curve.csv's last row
}

}  // namespace breccia::capi

namespace {

const CrushTest& crush_of(const brc_world* h) {
  if (!h->crush)
    fail(BRC_STATE_ERROR, "not a crush world (make one with brc_world_create_crush, or load a crush's checkpoint)");
  return *h->crush;
}

void in_range(double v, double lo, double hi, const char* name, const char* unit) {
  if (!(v >= lo && v <= hi))  // NaN fails too
    fail(BRC_INVALID_ARGUMENT, std::string("def.") + name + " must be in [" + num(lo) + ", " + num(hi) + "]" + unit +
                                   " (got " + num(v) + ")");
}

// The def's fields, named, in the ranges of the scenario's [crush] keys.
void check_def(const brc_crush_def& d) {
  if (d.cookie != kCookieCrush)
    fail(BRC_INVALID_ARGUMENT, "def not initialised (fill it with brc_crush_def_default first)");
  in_range(d.diameter, 1e-4, 1e3, "diameter", " m");
  in_range(d.platen_speed, 0.0, 1e3, "platen_speed", " m/s (0: the quasi-static rule)");
  in_range(d.speed_fraction, 1e-6, 1.0, "speed_fraction", "");
  in_range(d.platen_friction, 0.0, 10.0, "platen_friction", "");
  in_range(d.force_drop, 0.01, 0.99, "force_drop", " (of the peak force)");
  in_range(d.split_fraction, 0.01, 1.0, "split_fraction", " (of the grain's area)");
  in_range(d.max_displacement, 1e-4, 0.9, "max_displacement", " (of d)");
  in_range(d.dt_fraction, 1e-3, 1.0, "dt_fraction", " (of the critical step)");
  if (d.sample_every < 0 || d.sample_every > INT64_MAX / 2)
    fail(BRC_INVALID_ARGUMENT, "def.sample_every must be in [0, 2^62] steps (got " + std::to_string(d.sample_every) + ")");
  if (d.size_index < 0 || d.grain_index < 0)
    fail(BRC_INVALID_ARGUMENT, "def.size_index and def.grain_index must be >= 0 (got " + std::to_string(d.size_index) +
                                   ", " + std::to_string(d.grain_index) + ")");
  if (d.random_orientation != 0 && d.random_orientation != 1)
    fail(BRC_INVALID_ARGUMENT, "def.random_orientation must be 0 or 1 (got " + std::to_string(d.random_orientation) + ")");
  if (d.series != 0 && d.series != 'A' && d.series != 'B' && d.series != 'I')
    fail(BRC_INVALID_ARGUMENT, "def.series must be 0 (the scenario's), 'A', 'B' or 'I' (got " +
                                   std::to_string(d.series) + ")");
}

CrushSettings settings_of(const brc_crush_def& d) {
  CrushSettings c;
  c.platen_speed = d.platen_speed;
  c.speed_fraction = d.speed_fraction;
  c.platen_friction = d.platen_friction;
  c.force_drop = d.force_drop;
  c.split_fraction = d.split_fraction;
  c.max_displacement = d.max_displacement;
  c.dt_fraction = d.dt_fraction;
  c.sample_every = d.sample_every;
  c.random_orientation = d.random_orientation != 0;
  return c;
}

void fill_def(brc_crush_def& d, const CrushSettings& c) {
  d.platen_speed = c.platen_speed;
  d.speed_fraction = c.speed_fraction;
  d.platen_friction = c.platen_friction;
  d.force_drop = c.force_drop;
  d.split_fraction = c.split_fraction;
  d.max_displacement = c.max_displacement;
  d.dt_fraction = c.dt_fraction;
  d.sample_every = c.sample_every;
  d.random_orientation = c.random_orientation ? 1 : 0;
}

// The spec crush_test_spec makes for a campaign's grain, from the def.
CrushSpec spec_of(const Scenario& sc, const brc_crush_def& d, std::int32_t threads) {
  const char series = d.series == 0 ? sc.crush.series : static_cast<char>(d.series);
  CrushSpec s;
  s.base = sc.series_spec(series);
  s.settings = settings_of(d);
  s.diameter = d.diameter;
  s.size_index = d.size_index;
  s.grain_index = d.grain_index;
  char name[96];
  std::snprintf(name, sizeof name, "%s_d%gm_g%d", series_name(series), s.diameter, s.grain_index + 1);
  s.base.name = name;
  s.base.step.threads = threads;
  try {
    validate_crush_spec(s);
  } catch (const std::invalid_argument& e) {
    fail(BRC_INVALID_ARGUMENT, std::string("def.series '") + series + "' of the scenario cannot crush: " + e.what());
  }
  return s;
}

template <class... P>
bool any(P*... p) {
  return ((p != nullptr) || ...);
}

}  // namespace

extern "C" {

brc_status brc_crush_def_default(brc_crush_def* def) {
  const char* const api = __func__;
  return guarded(api, [&] {
    need(def, "def");
    std::memset(def, 0, sizeof *def);
    fill_def(*def, CrushSettings{});
    def->diameter = CrushSpec{}.diameter;
    def->cookie = kCookieCrush;
  });
}

brc_status brc_scenario_get_crush_def(const brc_scenario* scenario, int32_t index, brc_crush_def* out) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const Scenario& sc = scenario_of(scenario);
    need(out, "out");
    if (sc.test != TestKind::crush)
      fail(BRC_STATE_ERROR, "not a crush scenario (test = \"crush\"): fill a def with brc_crush_def_default");
    const auto sizes = static_cast<std::int64_t>(sc.crush.diameters.size());
    id_ok(index, sizes * sc.crush.grains, "grain index");
    const CrushSpec s = crush_test_spec(sc, index / sc.crush.grains, index % sc.crush.grains);
    brc_crush_def d;
    std::memset(&d, 0, sizeof d);
    fill_def(d, s.settings);
    d.diameter = s.diameter;
    d.size_index = s.size_index;
    d.grain_index = s.grain_index;
    d.series = sc.crush.series;
    d.cookie = kCookieCrush;
    *out = d;
  });
}

brc_status brc_world_create_crush_abi(int32_t abi_version, const brc_scenario* scenario, const brc_crush_def* def,
                                      int32_t threads, brc_world** out_world) {
  const char* const api = "brc_world_create_crush";  // the name callers write (the inline wrapper)
  return guarded(api, [&] {
    need(out_world, "out_world");
    *out_world = nullptr;
    abi_ok(abi_version);
    const Scenario& sc = scenario_of(scenario);
    need(def, "def");
    check_def(*def);
    if (threads < 1 || threads > 1024)
      fail(BRC_INVALID_ARGUMENT, "threads must be in 1..1024 (got " + std::to_string(threads) + ")");
    auto t = std::make_unique<CrushTest>(spec_of(sc, *def, threads));
    auto h = std::make_unique<brc_world>();
    install_crush(h.get(), std::move(t));
    *out_world = registry_add(h.get());
    h.release();
  });
}

brc_status brc_world_get_crush_status(const brc_world* world, brc_crush_status* out) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    need(out, "out");
    const CrushTest& t = crush_of(h);
    const World& w = t.world();
    const CrushState& st = t.state();
    brc_crush_status r;
    std::memset(&r, 0, sizeof r);
    r.done = t.done() ? 1 : 0;
    r.end_reason = static_cast<std::int32_t>(st.end);
    r.size_index = t.spec().size_index;
    r.grain_index = t.spec().grain_index;
    r.series = t.spec().base.breakage.unbreakable ? 'I' : t.spec().base.breakage.enabled ? 'B' : 'A';
    r.fragments = world_fragments(w).count;
    for (const BreakEvent& e : w.breaks) {
      r.breaks_tension += e.mode == BreakMode::tension;
      r.breaks_compression += e.mode == BreakMode::compression;
      r.breaks_shear += e.mode == BreakMode::shear;
    }
    r.bonds = static_cast<std::int32_t>(w.bonds.size());
    r.steps = st.steps;
    r.peak_step = st.peak_step;
    r.first_break_step = st.first_break_step;
    r.diameter = t.spec().diameter;
    r.platen_speed = st.speed;
    r.dt = w.config.dt;
    r.gap0 = st.gap0;
    r.force = t.force();
    r.stress = t.stress();
    r.displacement = t.displacement();
    r.progress = t.progress();
    r.peak_force = st.peak_force;
    r.peak_stress = st.peak_force / t.spec().diameter;
    r.peak_displacement = st.peak_displacement;
    r.first_break_force = st.first_break_force;
    r.first_break_displacement = st.first_break_displacement;
    r.largest_fragment = st.largest_fragment;
    *out = r;
  });
}

brc_status brc_world_get_crush_curve(const brc_world* world, int32_t capacity, double* displacement, double* force,
                                     int32_t* count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    crush_of(h);
    const auto& c = h->curve;
    if (!sized(static_cast<std::int64_t>(c.force.size()), capacity, any(displacement, force), count, "curve points"))
      return;
    if (displacement && !c.displacement.empty())
      std::memcpy(displacement, c.displacement.data(), c.displacement.size() * sizeof(double));
    if (force && !c.force.empty()) std::memcpy(force, c.force.data(), c.force.size() * sizeof(double));
  });
}

brc_status brc_world_get_fragment_sizes(const brc_world* world, int32_t capacity, double* area, double* diameter,
                                        int32_t* count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const World& w = live(world)->world();
    const Fragments fr = world_fragments(w);
    if (!sized(fr.count, capacity, any(area, diameter), count, "fragments")) return;
    const std::vector<double> a = fragment_areas(fr, w.bodies.area);
    const std::vector<double> d = fragment_equivalent_diameters(fr, w.bodies.area);
    if (area && !a.empty()) std::memcpy(area, a.data(), a.size() * sizeof(double));
    if (diameter && !d.empty()) std::memcpy(diameter, d.data(), d.size() * sizeof(double));
  });
}

}  // extern "C"
