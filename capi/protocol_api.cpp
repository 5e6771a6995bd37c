// C API, high level: scenarios, protocol worlds run stage by stage, and their
// measurements (the rows of the CLI's curves.csv).
#include <cstdio>
#include <cstring>
#include <fstream>

#include "handles.hpp"
#include "internal.hpp"
#include "app/scenario.hpp"
#include "measure/balance.hpp"
#include "measure/sample.hpp"
#include "step/critical_dt.hpp"

using namespace breccia;
using namespace breccia::capi;

struct brc_scenario {
  static constexpr std::uint64_t kLiveMagic = 0x6272635f7363656eull;  // "brc_scen"
  std::uint64_t magic = kLiveMagic;
  Scenario sc;
};

namespace {

HandleTable<brc_scenario>& scenarios() {
  static HandleTable<brc_scenario> t;
  return t;
}

// As for worlds: callers hold a token of the table, never the address.
const brc_scenario* live_scenario(const brc_scenario* token) {
  if (token == nullptr) fail(BRC_INVALID_HANDLE, "scenario is NULL");
  const brc_scenario* p = scenarios().find(token);
  if (p == nullptr)
    fail(BRC_INVALID_HANDLE, "scenario is not a live handle (destroyed, or not made by brc_scenario_*)");
  if (p->magic != brc_scenario::kLiveMagic) fail(BRC_INVALID_HANDLE, "scenario handle is corrupt");
  return p;
}

void publish(Scenario&& sc, brc_scenario** out) {
  auto p = std::make_unique<brc_scenario>();
  p->sc = std::move(sc);
  *out = static_cast<brc_scenario*>(scenarios().add(p.get()));
  p.release();
}

/// Scenario errors name the file, key and range: bad input, not a bad file.
Scenario parse_or_fail(const std::string& text, const std::string& origin) {
  try {
    return parse_scenario(text, origin);
  } catch (const ScenarioError& e) {
    fail(BRC_INVALID_ARGUMENT, e.what());
  }
}

std::int64_t test_count(const Scenario& sc) {
  if (sc.test == TestKind::crush)
    return static_cast<std::int64_t>(sc.crush.diameters.size()) * sc.crush.grains;
  if (sc.test == TestKind::oedometer) return static_cast<std::int64_t>(sc.series.size()) * sc.seeds;
  return static_cast<std::int64_t>(sc.series.size()) * static_cast<std::int64_t>(sc.sigma3_mpa.size()) * sc.seeds;
}

// Test `index` in the CLI's order: series, then sigma3, then sample.
struct TestIndex {
  char series;
  double sigma3_mpa;
  int seed;
};
TestIndex test_index(const Scenario& sc, std::int32_t index) {
  const auto k = static_cast<std::size_t>(index), ns = sc.sigma3_mpa.size(), nk = static_cast<std::size_t>(sc.seeds);
  return {sc.series[k / (ns * nk)], sc.sigma3_mpa[(k / nk) % ns], static_cast<int>(k % nk)};
}

// A crush scenario's tests are grains, made by brc_world_create_crush.
void biaxial_scenario(const Scenario& sc) {
  if (sc.test == TestKind::crush)
    fail(BRC_STATE_ERROR, "a crush scenario (test = \"crush\"): its grains are made by brc_world_create_crush "
                          "from brc_scenario_get_crush_def");
  if (sc.test == TestKind::oedometer)
    fail(BRC_STATE_ERROR, "an oedometer scenario (test = \"oedometer\"): its tests are made by "
                          "brc_world_create_oedometer from brc_scenario_get_oedometer_def");
}

BiaxialTest& protocol(const brc_world* h) {
  if (h->crush)
    fail(BRC_STATE_ERROR, "a crush world: its state is read with brc_world_get_crush_status and "
                          "brc_world_get_crush_curve");
  if (h->oedo)
    fail(BRC_STATE_ERROR, "an oedometer world: its state is read with brc_world_get_oedometer_status and "
                          "brc_world_get_oedometer_stages");
  if (!h->test)
    fail(BRC_STATE_ERROR, "not a protocol world (make one with brc_world_create_test, or load a checkpoint "
                          "that holds a test)");
  return *h->test;
}

void copy_line(const std::string& s, char* buffer, std::int32_t capacity, std::int32_t* length) {
  need(length, "length");
  capacity_ok(capacity);
  *length = static_cast<std::int32_t>(s.size());
  if (!buffer) return;
  if (static_cast<std::int64_t>(capacity) < *length + std::int64_t{1})
    fail(BRC_BUFFER_TOO_SMALL, "capacity " + std::to_string(capacity) + " < " + std::to_string(*length + 1) +
                                   " (the text and its NUL; the length is in *length)");
  std::memcpy(buffer, s.c_str(), s.size() + 1);
}

}  // namespace

namespace breccia::capi {

const Scenario& scenario_of(const brc_scenario* token) { return live_scenario(token)->sc; }

}  // namespace breccia::capi

extern "C" {

brc_status brc_scenario_load_file(const char* path, brc_scenario** out_scenario) {
  const char* const api = __func__;
  return guarded(api, [&] {
    need(out_scenario, "out_scenario");
    *out_scenario = nullptr;
    need(path, "path");
    if (path[0] == '\0') fail(BRC_INVALID_ARGUMENT, "path is empty");
    // FileError (BRC_FILE_ERROR) for a directory, a device, a fifo or a file
    // over kMaxScenarioBytes: refused before reading it.
    publish(parse_or_fail(read_scenario_text(path), path), out_scenario);
  });
}

brc_status brc_scenario_load_string(const char* toml, brc_scenario** out_scenario) {
  const char* const api = __func__;
  return guarded(api, [&] {
    need(out_scenario, "out_scenario");
    *out_scenario = nullptr;
    need(toml, "toml");
    const std::size_t n = strnlen(toml, kMaxScenarioBytes + 1);
    if (n > kMaxScenarioBytes)
      fail(BRC_INVALID_ARGUMENT, "toml is longer than the " + std::to_string(kMaxScenarioBytes) +
                                     " bytes a scenario may have");
    publish(parse_or_fail(std::string(toml, n), "<string>"), out_scenario);
  });
}

brc_status brc_scenario_paper(int32_t quick, brc_scenario** out_scenario) {
  const char* const api = __func__;
  return guarded(api, [&] {
    need(out_scenario, "out_scenario");
    *out_scenario = nullptr;
    if (quick != 0 && quick != 1) fail(BRC_INVALID_ARGUMENT, "quick must be 0 or 1 (got " + std::to_string(quick) + ")");
    Scenario sc = paper_scenario();
    if (quick) sc = quick_scenario(sc);
    publish(std::move(sc), out_scenario);
  });
}

brc_status brc_scenario_destroy(brc_scenario* scenario) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_scenario* p = const_cast<brc_scenario*>(live_scenario(scenario));
    scenarios().remove(scenario);
    p->magic = 0;
    delete p;
  });
}

int32_t brc_scenario_is_valid(const brc_scenario* scenario) {
  return scenario != nullptr && scenarios().find(scenario) != nullptr ? 1 : 0;
}

brc_status brc_scenario_get_info(const brc_scenario* scenario, brc_scenario_info* out) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_scenario* p = live_scenario(scenario);
    need(out, "out");
    brc_scenario_info r;
    std::memset(&r, 0, sizeof r);
    r.tests = static_cast<std::int32_t>(test_count(p->sc));
    r.shear = p->sc.shear ? 1 : 0;
    r.checkpoint_every = p->sc.checkpoint_every;
    std::snprintf(r.name, sizeof r.name, "%s", p->sc.name.c_str());
    *out = r;
  });
}

brc_status brc_scenario_get_test(const brc_scenario* scenario, int32_t index, int32_t* out_series,
                                 double* out_sigma3) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_scenario* p = live_scenario(scenario);
    biaxial_scenario(p->sc);
    id_ok(index, test_count(p->sc), "test index");
    const TestIndex t = test_index(p->sc, index);
    if (out_series) *out_series = t.series;
    if (out_sigma3) *out_sigma3 = 1.0e6 * t.sigma3_mpa;
  });
}

brc_status brc_world_create_test_abi(int32_t abi_version, const brc_scenario* scenario, int32_t index,
                                     int32_t threads, brc_world** out_world) {
  const char* const api = "brc_world_create_test";  // the name callers write (the inline wrapper)
  return guarded(api, [&] {
    need(out_world, "out_world");
    *out_world = nullptr;
    abi_ok(abi_version);
    const brc_scenario* p = live_scenario(scenario);
    biaxial_scenario(p->sc);
    id_ok(index, test_count(p->sc), "test index");
    if (threads < 1 || threads > 1024)
      fail(BRC_INVALID_ARGUMENT, "threads must be in 1..1024 (got " + std::to_string(threads) + ")");
    const TestIndex ti = test_index(p->sc, index);
    BiaxialSpec spec = p->sc.test_spec(ti.series, ti.sigma3_mpa, ti.seed);
    spec.step.threads = threads;  // as run_test does
    auto h = std::make_unique<brc_world>();
    h->test = std::make_unique<BiaxialTest>(spec);
    h->shear = p->sc.shear;
    *out_world = registry_add(h.get());
    h.release();
  });
}

brc_status brc_world_get_protocol_status(const brc_world* world, brc_protocol_status* out) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    need(out, "out");
    const BiaxialTest& t = protocol(h);
    brc_protocol_status r;
    std::memset(&r, 0, sizeof r);
    r.stage = static_cast<std::int32_t>(t.state().stage);
    r.series = !t.spec().breakage.enabled ? 'A' : t.spec().breakage.unbreakable ? 'I' : 'B';
    r.shear = h->shear ? 1 : 0;
    r.stage_steps = t.state().stage_steps;
    r.sigma3 = t.spec().compaction.sigma3;
    r.progress = t.progress();
    r.axial_strain = t.axial_strain();
    r.unbalanced = unbalanced_ratio(t.world());
    if (!h->shear && t.state().stage == Stage::shear) {
      r.stage = BRC_STAGE_DONE;  // the scenario stops after compaction
      r.progress = 1.0;
    }
    *out = r;
  });
}

brc_status brc_world_run_stage(brc_world* world, int64_t max_steps, int64_t* out_steps) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    if (!h->crush && !h->oedo) protocol(h);  // a crush has one stage, to its end
    if (max_steps < 0) fail(BRC_INVALID_ARGUMENT, "max_steps must be >= 0 (got " + std::to_string(max_steps) + ")");
    if (h->refuse_unsafe_dt && !h->dt_checked) {
      const TimeStepCheck c = check_time_step(h->world());
      if (c.unsafe) fail(BRC_STATE_ERROR, c.message);
      h->dt_checked = true;
    }
    std::int64_t n = 0;
    refuse_if_failed(h, "step");
    step_or_mark_failed(h, [&] {
      if (h->crush || h->oedo || h->shear || h->test->state().stage == Stage::compaction)
        n = step_recorded(h, max_steps, true);
    });
    if (out_steps) *out_steps = n;
  });
}

brc_status brc_world_get_sample(const brc_world* world, brc_sample* out) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    need(out, "out");
    const Sample s = protocol(h).sample();
    const SampleGeometry& g = s.geom;
    brc_sample r;
    std::memset(&r, 0, sizeof r);
    r.step = s.step;
    r.time = s.time;
    r.stage = g.stage;
    r.contacts = s.contacts;
    r.rattlers = s.rattlers;
    r.fragments = s.fragments;
    r.breaks_tension = s.breaks_tension;
    r.breaks_compression = s.breaks_compression;
    r.breaks_shear = s.breaks_shear;
    r.axial_strain = g.axial_strain;
    r.volumetric_strain = g.volumetric_strain;
    r.width = g.width;
    r.height = g.height;
    r.area = g.area;
    r.sxx_boundary = g.sxx_boundary;
    r.syy_boundary = g.syy_boundary;
    r.s1_boundary = s.s1_boundary;
    r.s3_boundary = s.s3_boundary;
    r.sin_phi_boundary = s.sin_phi_boundary;
    r.sxx = s.stress.xx;
    r.syy = s.stress.yy;
    r.sxy = 0.5 * (s.stress.xy + s.stress.yx);
    r.s1 = s.s1;
    r.s3 = s.s3;
    r.sin_phi = s.sin_phi;
    r.stress_angle = s.stress_angle;
    r.z = s.z;
    r.z_no_rattlers = s.z_no_rattlers;
    r.fabric_a = s.aniso.a;
    r.fabric_theta = s.aniso.theta_a;
    r.a_n = s.aniso.a_n;
    r.a_t = s.aniso.a_t;
    r.eq7 = s.eq7;
    r.bonds_broken_pct = s.bonds_broken_pct;
    r.particles_broken_pct = s.particles_broken_pct;
    r.kinetic_energy = s.kinetic_energy;
    r.max_overlap_rel = s.max_overlap_rel;
    r.mean_overlap_rel = s.mean_overlap_rel;
    r.unbalanced = s.unbalanced;
    *out = r;
  });
}

brc_status brc_world_get_sample_csv(const brc_world* world, char* buffer, int32_t capacity, int32_t* length) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    need(length, "length");
    copy_line(sample_csv_row(protocol(h).sample()), buffer, capacity, length);
  });
}

brc_status brc_sample_csv_header(char* buffer, int32_t capacity, int32_t* length) {
  const char* const api = __func__;
  return guarded(api, [&] { copy_line(sample_csv_header(), buffer, capacity, length); });
}

}  // extern "C"
