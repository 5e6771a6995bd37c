#include "app/oedometer_run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/curves_resume.hpp"
#include "app/export_csv.hpp"
#include "app/interrupt.hpp"
#include "app/test_tracker.hpp"
#include "format/checkpoint.hpp"
#include "format/oedometer_blob.hpp"
#include "format/protocol_calls.hpp"
#include "format/record.hpp"
#include "format/safe_write.hpp"
#include "format/state_hash.hpp"

namespace fs = std::filesystem;

namespace breccia {
namespace {

using Json = nlohmann::ordered_json;

Json num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string stage_row(const OedometerRecord& r) {
  char b[512];
  std::snprintf(b, sizeof b,
                "%d,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d,%.9g,%.9g,%.9g,%.6g,%lld,%lld,%d",
                r.stage, r.stage == 0 ? "compaction" : r.unloading ? "unload" : "load", r.target, r.sigma_v,
                r.sigma_v_bottom, r.sigma_h, r.k0, r.void_ratio, r.porosity, r.width, r.height, r.bonds_broken,
                r.fragments, r.hardin_br, r.einav_br, r.fractal_dimension, r.unbalanced,
                static_cast<long long>(r.steps), static_cast<long long>(r.step), r.balanced ? 1 : 0);
  return b;
}

// stages.csv and grading.csv from the state: rewritten whole at each stage's
// end, so a resumed test's files are the uninterrupted run's.
void write_stage_files(const OedometerState& st, const std::string& dir) {
  std::ostringstream s, g;
  s << oedometer_stages_header() << "\n";
  g << "stage,sigma_v_pa,size_m,passing_fraction\n";
  char b[128];
  for (std::size_t k = 0; k < st.sieves.size(); ++k) {
    std::snprintf(b, sizeof b, "initial,0,%.9g,%.9g\n", st.sieves[k], st.initial_passing[k] / 100.0);
    g << b;
  }
  for (const OedometerRecord& r : st.records) {
    s << stage_row(r) << "\n";
    for (std::size_t k = 0; k < st.sieves.size(); ++k) {
      std::snprintf(b, sizeof b, "%d,%.9g,%.9g,%.9g\n", r.stage, r.sigma_v, st.sieves[k], r.passing[k] / 100.0);
      g << b;
    }
  }
  write_text_atomic(dir + "/stages.csv", s.str());
  write_text_atomic(dir + "/grading.csv", g.str());
}

std::string curve_row(const OedometerTest& t) {
  const OedometerRecord r = t.measure();
  char b[256];
  std::snprintf(b, sizeof b, "%lld,%.9g,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.6g", static_cast<long long>(t.world().step),
                t.world().time, t.state().stage, r.target, r.sigma_v, r.sigma_v_bottom, r.sigma_h, r.void_ratio,
                r.bonds_broken, r.unbalanced);
  return b;
}

Json slope_json(const SlopeFit& f) {
  return {{"index", f.ok ? num(f.index) : Json(nullptr)}, {"r2", f.ok ? num(f.r2) : Json(nullptr)},
          {"from_pa", f.ok ? num(f.from) : Json(nullptr)},  {"to_pa", f.ok ? num(f.to) : Json(nullptr)},
          {"points", f.points}};
}

void write_oedometer_summary(const TestResult& r, const OedometerTest& t, const std::string& path) {
  const OedometerState& st = t.state();
  const CompressionCurve c = analyse_stages(st.records);
  Json j;
  j["name"] = r.name;
  j["test"] = "oedometer";
  j["series"] = series_name(r.series);
  j["seed_index"] = r.seed_index;
  j["seed"] = r.seed;
  j["grains"] = t.spec().base.generation.count;
  j["cells"] = r.bodies;
  j["bonds"] = r.bonds;
  j["solid_area_m2"] = num(st.solid_area);
  j["grading_cutoff_m"] = num(st.d_cut);
  j["sieves_m"] = st.sieves;
  j["initial_passing_fraction"] = [&] {
    std::vector<double> f;
    for (const double p : st.initial_passing) f.push_back(p / 100.0);
    return f;
  }();
  j["yield"] = {{"method", "maximum curvature of e against log10 sigma_v (loading stages)"},
                {"stress_pa", c.yield_point >= 0 ? num(c.yield_stress) : Json(nullptr)},
                {"curvature_per_decade", num(c.curvature)}};
  j["compression_index"] = slope_json(c.cc);
  j["swelling_index"] = slope_json(c.cs);
  j["stages_capped"] = r.stages_capped;
  j["stages"] = stages_json(st.records);
  j["breaks"] = {{"tension", r.breaks_tension}, {"compression", r.breaks_compression}, {"shear", r.breaks_shear}};
  j["breaks_total"] = r.breaks;
  j["dt_s"] = num(t.world().config.dt);
  j["steps"] = r.steps;
  j["wall_seconds"] = num(r.wall_seconds);
  j["state_hash"] = r.state_hash;
  j["warning"] = r.warning;
  j["error"] = r.error;
  j["layout_hash"] = hex64(layout_hash());
  j["breccia_version"] = BRECCIA_VERSION_STRING;
  write_text_atomic(path, j.dump(2) + "\n");
}

// What the end state says: breaks by mode, the stages, the indices.
void fill_result(TestResult& r, const OedometerTest& t) {
  const World& w = t.world();
  r.breaks = static_cast<int>(w.breaks.size());
  r.breaks_tension = r.breaks_compression = r.breaks_shear = 0;
  for (const BreakEvent& e : w.breaks) {
    r.breaks_tension += e.mode == BreakMode::tension;
    r.breaks_compression += e.mode == BreakMode::compression;
    r.breaks_shear += e.mode == BreakMode::shear;
  }
  const auto& rec = t.state().records;
  r.stages = static_cast<int>(rec.size());
  r.stages_capped = 0;
  for (const OedometerRecord& x : rec) r.stages_capped += !x.balanced;
  const CompressionCurve c = analyse_stages(rec);
  r.yield_stress = c.yield_point >= 0 ? c.yield_stress : 0.0;
  r.compression_index = c.cc.ok ? c.cc.index : NAN;
  r.swelling_index = c.cs.ok ? c.cs.index : NAN;
  if (!rec.empty()) {
    r.e_initial = rec.front().void_ratio;
    const std::size_t top = t.spec().settings.stresses.size() - 1;
    r.e_at_max = rec[std::min(top, rec.size() - 1)].void_ratio;
    r.hardin_br = rec.back().hardin_br;
    r.fragments = rec.back().fragments;
  }
}

// A fresh test, or one resumed from its checkpoint and tracker.
std::unique_ptr<OedometerTest> start(const OedometerSpec& s, const std::string& dir, int threads,
                                     const TestControl& ctl, TestTracker& tk) {
  if (ctl.resume_from.empty()) {
    auto t = std::make_unique<OedometerTest>(s);
    tk.warning = t->warning();
    return t;
  }
  ResumePoint rp = load_resume_point(ctl.resume_from, threads);
  LoadedCheckpoint& c = rp.checkpoint;
  const OedometerImage img = decode_oedometer(c.protocol_blob);
  tk = std::move(rp.tracker);
  auto t = std::make_unique<OedometerTest>(img.spec, std::move(c.world), img.state);
  truncate_curves(dir + "/curve.csv", tk.step, oedometer_curve_header());
  return t;
}

TestResult first_result(const OedometerSpec& spec, const std::string& dir) {
  TestResult r;
  r.oedometer = true;
  r.dir = dir;
  r.name = spec.base.name;
  r.series = spec.base.breakage.unbreakable ? 'I' : spec.base.breakage.enabled ? 'B' : 'A';
  r.seed = spec.base.generation.seed;
  r.seed_index = spec.seed_index;
  return r;
}

}  // namespace

const char* oedometer_stages_header() {
  return "stage,kind,target_pa,sigma_v_pa,sigma_v_bottom_pa,sigma_h_pa,k0,void_ratio,porosity,width_m,height_m,"
         "bonds_broken,fragments,hardin_br,einav_br,fractal_dimension,unbalanced,stage_steps,step,balanced";
}

const char* oedometer_curve_header() {
  return "step,time_s,stage,target_pa,sigma_v_pa,sigma_v_bottom_pa,sigma_h_pa,void_ratio,bonds_broken,unbalanced";
}

CompressionCurve analyse_stages(const std::vector<OedometerRecord>& records) {
  std::vector<double> ls, le, us, ue;
  for (const OedometerRecord& r : records) {
    if (!(r.sigma_v > 0.0)) continue;  // (a platen off the sample has no place on a log axis)
    (r.unloading ? us : ls).push_back(r.sigma_v);
    (r.unloading ? ue : le).push_back(r.void_ratio);
  }
  return analyse_compression(ls, le, us, ue);
}

Json stages_json(const std::vector<OedometerRecord>& records) {
  Json a = Json::array();
  for (const OedometerRecord& r : records)
    a.push_back({{"stage", r.stage},
                 {"kind", r.stage == 0 ? "compaction" : r.unloading ? "unload" : "load"},
                 {"target_pa", num(r.target)},
                 {"sigma_v_pa", num(r.sigma_v)},
                 {"sigma_h_pa", num(r.sigma_h)},
                 {"k0", num(r.k0)},
                 {"void_ratio", num(r.void_ratio)},
                 {"porosity", num(r.porosity)},
                 {"bonds_broken", r.bonds_broken},
                 {"fragments", r.fragments},
                 {"hardin_br", num(r.hardin_br)},
                 {"einav_br", num(r.einav_br)},
                 {"fractal_dimension", num(r.fractal_dimension)},
                 {"unbalanced", num(r.unbalanced)},
                 {"stage_steps", r.steps},
                 {"balanced", r.balanced}});
  return a;
}

TestResult run_oedometer_test(const OedometerSpec& spec, const std::string& dir, int threads,
                              std::int64_t checkpoint_every, const std::function<void(Stage, double)>& on_progress,
                              const std::string& record_path, std::int64_t record_checkpoint_every,
                              const TestControl& ctl) {
  const auto t_start = std::chrono::steady_clock::now();
  TestResult r = first_result(spec, dir);
  fs::create_directories(dir);
  OedometerSpec s = spec;
  if (threads > 0) s.base.step.threads = threads;
  std::error_code ec;
  if (ctl.resume_from.empty()) fs::remove(dir + "/summary.json", ec);
  if (!ctl.resume_from.empty() && !record_path.empty())
    throw std::invalid_argument("a resumed test cannot write a run record");
  TestTracker tk;
  const std::unique_ptr<OedometerTest> tp = start(s, dir, threads, ctl, tk);
  OedometerTest& t = *tp;
  World& w = t.world();
  r.warning = tk.warning;
  r.bodies = static_cast<int>(w.bodies.size());
  r.bonds = static_cast<int>(w.bonds.size());
  r.dt = w.config.dt;
  std::ofstream curve(dir + "/curve.csv", ctl.resume_from.empty() ? std::ios::trunc : std::ios::app);
  if (ctl.resume_from.empty()) curve << oedometer_curve_header() << "\n";
  write_stage_files(t.state(), dir);
  const double wall_before = tk.wall_seconds;
  auto blob = [&] { return encode_oedometer({t.spec(), t.state()}); };
  auto save_point = [&](const std::string& path) {
    if (!curve.flush()) throw std::runtime_error("cannot write " + dir + "/curve.csv");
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
  constexpr std::int64_t kCurveEvery = 500;
  while (!t.done()) {
    if (w.step % kCurveEvery == 0) {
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
    const int stage = t.state().stage;
    t.step();
    if (rec) journal_protocol_step(*rec, w, t.state().stage != stage);
    if (t.state().stage != stage) write_stage_files(t.state(), dir);
  }
  curve << curve_row(t) << "\n";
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
  fill_result(r, t);
  r.wall_seconds = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  write_oedometer_summary(r, t, dir + "/summary.json");
  return r;
}

}  // namespace breccia
