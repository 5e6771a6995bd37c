#include "app/crush_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "app/curves_resume.hpp"
#include "app/export_csv.hpp"
#include "app/interrupt.hpp"
#include "app/test_tracker.hpp"
#include "format/checkpoint.hpp"
#include "format/crush_blob.hpp"
#include "format/protocol_calls.hpp"
#include "format/record.hpp"
#include "format/safe_write.hpp"
#include "format/state_hash.hpp"
#include "measure/fragments.hpp"
#include "measure/sample.hpp"
#include "step/weibull_strength.hpp"

namespace fs = std::filesystem;

namespace breccia {
namespace {

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string curve_row(const CrushTest& t) {
  const World& w = t.world();
  std::size_t broken = 0;
  for (std::size_t k = 0; k < w.bonds.size(); ++k) broken += !w.bonds.intact(k);
  double ke = 0.0;
  const Bodies& b = w.bodies;
  for (std::size_t i = 0; i < b.size(); ++i)
    ke += 0.5 * b.mass[i] * (b.vx[i] * b.vx[i] + b.vy[i] * b.vy[i]) + 0.5 * b.inertia[i] * b.w[i] * b.w[i];
  char buf[512];
  std::snprintf(buf, sizeof buf, "%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%zu,%d,%.6g",
                static_cast<long long>(w.step), w.time, t.displacement(), t.displacement() / t.spec().diameter,
                t.force(), t.stress(), w.walls[0].force_n, w.walls[1].force_n, broken, world_fragments(w).count,
                ke);
  return buf;
}

// What the end state says of the grain: its fragments and how its bonds failed.
void fill_result(TestResult& r, const CrushTest& t, nlohmann::ordered_json& j) {
  const World& w = t.world();
  const CrushState& st = t.state();
  const Fragments fr = world_fragments(w);
  std::vector<double> d = fragment_equivalent_diameters(fr, w.bodies.area);
  std::sort(d.begin(), d.end(), std::greater<>());
  const std::vector<double> area = fragment_areas(fr, w.bodies.area);
  double total = 0.0, largest = 0.0;
  for (const double a : area) {
    total += a;
    largest = std::max(largest, a);
  }
  int tension = 0, compression = 0, shear = 0, at_peak = 0;
  for (const BreakEvent& e : w.breaks) {
    tension += e.mode == BreakMode::tension;
    compression += e.mode == BreakMode::compression;
    shear += e.mode == BreakMode::shear;
    at_peak += e.step < st.peak_step;
  }
  r.breaks_tension = tension;
  r.breaks_compression = compression;
  r.breaks_shear = shear;
  r.breaks = static_cast<int>(w.breaks.size());
  r.fragments = fr.count;
  r.peak_force = st.peak_force;
  r.crush_sigma = st.peak_force / t.spec().diameter;
  j["peak_force_n_per_m"] = num(st.peak_force);
  j["sigma_pa"] = num(r.crush_sigma);
  j["displacement_at_peak_m"] = num(st.peak_displacement);
  j["strain_at_peak"] = num(st.peak_displacement / t.spec().diameter);
  j["first_break_force_n_per_m"] = st.first_break_step >= 0 ? num(st.first_break_force) : nullptr;
  j["first_break_displacement_m"] = st.first_break_step >= 0 ? num(st.first_break_displacement) : nullptr;
  j["end"] = crush_end_name(st.end);
  j["force_final_n_per_m"] = num(t.force());
  j["displacement_final_m"] = num(t.displacement());
  j["fragments"] = fr.count;
  j["fragment_diameters_m"] = d;
  j["largest_fragment_area_fraction"] = num(total > 0.0 ? largest / total : 0.0);
  j["breaks"] = {{"tension", tension}, {"compression", compression}, {"shear", shear}};
  j["breaks_total"] = r.breaks;
  j["breaks_before_peak"] = at_peak;
}

void write_crush_summary(const TestResult& r, const CrushTest& t, const std::string& path) {
  const CrushSpec& s = t.spec();
  nlohmann::ordered_json j;
  j["name"] = r.name;
  j["test"] = "crush";
  j["series"] = series_name(r.series);
  j["size_index"] = s.size_index;
  j["grain_index"] = s.grain_index;
  j["seed_index"] = r.seed_index;
  j["seed"] = r.seed;
  j["grain_seed"] = crush_seed(s.base.generation.seed, s.size_index, s.grain_index);
  j["diameter_m"] = num(s.diameter);
  j["cells"] = r.bodies;
  j["bonds"] = r.bonds;
  TestResult tmp = r;
  fill_result(tmp, t, j);
  j["platen_speed_m_s"] = num(t.state().speed);
  j["platen_friction"] = num(s.settings.platen_friction);
  j["force_drop"] = num(s.settings.force_drop);
  j["split_fraction"] = num(s.settings.split_fraction);
  j["dt_s"] = num(t.world().config.dt);
  // Only when set, as in a biaxial test's summary.
  const WeibullStrength& law = s.base.breakage.weibull;
  if (law.on())
    j["strength_law"] = {{"weibull_modulus", num(law.modulus)},
                         {"weibull_reference_diameter_m", num(law.reference_diameter)},
                         {"size_exponent", num(law.exponent())}};
  j["steps"] = r.steps;
  j["wall_seconds"] = num(r.wall_seconds);
  j["state_hash"] = r.state_hash;
  j["warning"] = r.warning;
  j["error"] = r.error;
  j["layout_hash"] = hex64(layout_hash());
  j["breccia_version"] = BRECCIA_VERSION_STRING;
  write_text_atomic(path, j.dump(2) + "\n");
}

// A fresh crush, or one resumed from its checkpoint and tracker.
std::unique_ptr<CrushTest> start(const CrushSpec& s, const std::string& dir, int threads, const TestControl& ctl,
                                 TestTracker& tk) {
  if (ctl.resume_from.empty()) {
    auto t = std::make_unique<CrushTest>(s);
    tk.warning = t->warning();
    return t;
  }
  ResumePoint rp = load_resume_point(ctl.resume_from, threads);
  LoadedCheckpoint& c = rp.checkpoint;
  const CrushImage img = decode_crush(c.protocol_blob);
  tk = std::move(rp.tracker);
  auto t = std::make_unique<CrushTest>(img.spec, std::move(c.world), img.state);
  truncate_curves(dir + "/curve.csv", tk.step, crush_curve_header());
  return t;
}

// Which grain a result is of.
TestResult first_result(const CrushSpec& spec, const std::string& dir) {
  TestResult r;
  r.crush = true;
  r.dir = dir;
  r.name = spec.base.name;
  r.series = spec.base.breakage.unbreakable ? 'I' : 'B';
  r.seed_index = spec.grain_index;
  r.seed = spec.base.generation.seed;
  r.size_index = spec.size_index;
  r.diameter = spec.diameter;
  return r;
}

}  // namespace

const char* crush_curve_header() {
  return "step,time_s,displacement_m,strain,force_n_per_m,stress_pa,force_bottom_n_per_m,force_top_n_per_m,"
         "bonds_broken,fragments,kinetic_energy_j";
}

std::int64_t crush_sample_every(const CrushTest& t) {
  const CrushSpec& s = t.spec();
  if (s.settings.sample_every > 0) return s.settings.sample_every;
  // A row every closure of d / 5000 (both platens move).
  return std::max<std::int64_t>(1, std::llround(s.diameter / 5000.0 / (2.0 * t.state().speed * t.world().config.dt)));
}

TestResult run_crush_test(const CrushSpec& spec, const std::string& dir, int threads, std::int64_t checkpoint_every,
                          const std::function<void(Stage, double)>& on_progress, const std::string& record_path,
                          std::int64_t record_checkpoint_every, const TestControl& ctl) {
  const auto t_start = std::chrono::steady_clock::now();
  TestResult r = first_result(spec, dir);
  fs::create_directories(dir);
  CrushSpec s = spec;
  if (threads > 0) s.base.step.threads = threads;
  std::error_code ec;
  if (ctl.resume_from.empty()) fs::remove(dir + "/summary.json", ec);
  if (!ctl.resume_from.empty() && !record_path.empty())
    throw std::invalid_argument("a resumed test cannot write a run record");
  TestTracker tk;
  const std::unique_ptr<CrushTest> tp = start(s, dir, threads, ctl, tk);
  CrushTest& t = *tp;
  World& w = t.world();
  r.warning = tk.warning;
  r.bodies = static_cast<int>(w.bodies.size());
  r.bonds = static_cast<int>(w.bonds.size());
  r.dt = w.config.dt;
  std::ofstream curve(dir + "/curve.csv", ctl.resume_from.empty() ? std::ios::trunc : std::ios::app);
  if (ctl.resume_from.empty()) curve << crush_curve_header() << "\n";
  const std::int64_t every = crush_sample_every(t);
  const double wall_before = tk.wall_seconds;
  auto blob = [&] { return encode_crush({t.spec(), t.state()}); };
  auto save_point = [&](const std::string& path) {
    tk.step = w.step;
    tk.wall_seconds = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    save_tracker(tracker_path(path), tk);
    save_checkpoint(path, w, blob());
  };
  std::unique_ptr<RecordWriter> rec;
  if (!record_path.empty()) {
    rec = std::make_unique<RecordWriter>(record_path, w, kRecordHashEvery, record_checkpoint_every, blob());
    journal_protocol_start(*rec, w);
  }
  while (!t.done()) {
    // (The break test reads the state, so a resumed crush writes the same rows.)
    const bool broke = !w.breaks.empty() && w.breaks.back().step + 1 == w.step;
    if (t.state().steps % every == 0 || broke) {
      curve << curve_row(t) << "\n";
      if (on_progress) on_progress(Stage::shear, t.progress());
    }
    if (stop_signal() != 0 || (ctl.stop_at_step >= 0 && w.step >= ctl.stop_at_step)) {
      const std::string ck = dir + "/checkpoint.brc";
      save_point(ck);
      if (rec) rec->close(w);  // the record ends at the stop, with its final hash
      curve.close();
      note_paused(r, w, dir, ck, tk.wall_seconds);
      return r;
    }
    if (checkpoint_every > 0 && w.step > 0 && w.step % checkpoint_every == 0) save_point(dir + "/checkpoint.brc");
    t.step();
    if (rec) journal_protocol_step(*rec, w, false);
  }
  curve << curve_row(t) << "\n";
  // (appended to on resume, so not through the atomic writer: checked here)
  curve.close();
  if (!curve) throw std::runtime_error(dir + "/curve.csv: write failed (disk full?)");
  r.steps = w.step;
  r.state_hash = hash_hex(state_hash(w));
  if (rec) {
    if (w.step % record_checkpoint_every != 0) rec->write_checkpoint(w, blob());
    rec->close(w);
  }
  write_breaks_csv(w, dir + "/breaks.csv");
  save_checkpoint(dir + "/final.brc", w, blob());
  nlohmann::ordered_json unused;
  fill_result(r, t, unused);
  r.wall_seconds = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  write_crush_summary(r, t, dir + "/summary.json");
  return r;
}

}  // namespace breccia
