#include "app/campaign.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <numbers>
#include <thread>
#include <unistd.h>

#include "geom/polygon.hpp"
#include "format/checkpoint.hpp"
#include "format/file_io.hpp"
#include "app/curves_resume.hpp"
#include "app/export_csv.hpp"
#include "app/export_vtk.hpp"
#include "app/interrupt.hpp"
#include "format/protocol_blob.hpp"
#include "app/progress.hpp"
#include "format/protocol_calls.hpp"
#include "app/merge.hpp"
#include "app/path_name.hpp"
#include "app/plan.hpp"
#include "format/record.hpp"
#include "format/safe_write.hpp"
#include "format/state_hash.hpp"
#include "app/table3.hpp"
#include "app/test_unit.hpp"
#include "app/test_tracker.hpp"
#include "measure/fragments.hpp"
#include "measure/grading.hpp"

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace breccia {
namespace {

double deg(double sin_phi) { return std::asin(std::clamp(sin_phi, -1.0, 1.0)) * 180.0 / std::numbers::pi; }

// Bodies per grain a test will have: a bonded grain is ~(k_min + k_max) / 2
// sub-particles. What a step costs, for the order of the tests and the time left.
double expected_bodies_per_grain(const BiaxialSpec& sp) {
  return sp.breakage.enabled ? 0.5 * (sp.breakage.k_min + sp.breakage.k_max) : 1.0;
}

// Grading by fragment (equivalent diameter, area) on log-spaced sieves.
GradingCurve fragment_grading(const World& w, std::span<const double> sieves) {
  const Fragments fr = world_fragments(w);
  const auto area = fragment_areas(fr, w.bodies.area);
  std::vector<GradingItem> items;
  for (const double a : area) items.push_back({equivalent_diameter(a), a});
  return grading_curve(items, sieves);
}

// JSON numbers cannot be NaN or infinite: those are written as null.
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

const char* peak_remark(const TestResult& r) {
  return r.peak_reached && !*r.peak_reached ? ", still rising at the end of shearing: a lower bound" : "";
}

std::string peak_text(const TestResult& r) {
  if (!std::isfinite(r.phi_peak_deg)) return "no friction angle (no shearing, or no compression peak)";
  char b[160];
  std::snprintf(b, sizeof b, "phi_peak=%.2f deg at strain %.4f%s", r.phi_peak_deg, r.axial_strain_at_peak,
                peak_remark(r));
  return b;
}

void note_paused(TestResult& r, const World& w, const std::string& dir, const std::string& checkpoint,
                 double wall_seconds) {
  write_breaks_csv(w, dir + "/breaks.csv");
  r.steps = w.step;
  r.state_hash = hash_hex(state_hash(w));
  r.paused_at = checkpoint;
  r.wall_seconds = wall_seconds;
}

void write_summary(const TestResult& r, const std::string& path) {
  nlohmann::json j;
  j["name"] = r.name;
  j["series"] = series_name(r.series);
  j["sigma3_mpa"] = num(r.sigma3_mpa);
  j["seed_index"] = r.seed_index;
  j["seed"] = r.seed;
  j["phi_peak_deg"] = num(r.phi_peak_deg);
  j["axial_strain_at_peak"] = num(r.axial_strain_at_peak);
  j["peak_reached"] = r.peak_reached ? nlohmann::json(*r.peak_reached) : nlohmann::json(nullptr);
  j["phi_residual_deg"] = num(r.phi_residual_deg);
  j["paper_phi_deg"] = num(paper_phi_deg(r.series, r.sigma3_mpa));
  j["bonds_broken_pct"] = num(r.bonds_broken_pct);
  j["bonds_broken_pct_at_third_of_strain"] = num(r.bonds_broken_pct_third);
  j["particles_broken_pct"] = num(r.particles_broken_pct);
  j["breaks"] = {{"tension", r.breaks_tension}, {"compression", r.breaks_compression}, {"shear", r.breaks_shear}};
  j["volumetric_strain_final"] = num(r.volumetric_strain_final);
  j["max_dilation"] = num(r.max_dilation);
  j["z_initial"] = num(r.z_initial);
  j["z_final"] = num(r.z_final);
  j["marsal_bg_pct"] = num(r.marsal_bg);
  j["hardin_br"] = num(r.hardin_br);
  j["max_overlap_rel"] = num(r.max_overlap_rel);
  j["lateral_stress_error"] = {{"max", num(r.lateral_error_max)},
                               {"mean", num(r.lateral_error_mean)},
                               {"at_peak", num(r.lateral_error_at_peak)}};
  j["calibration"] = {{"contact_stiffness_scale", num(r.stiffness_scale)},
                      {"strength_scale", num(r.strength_scale)},
                      {"dt_s", num(r.dt)},
                      {"damping_translational_per_s", num(r.damp_t)},
                      {"damping_rotational_per_s", num(r.damp_r)},
                      {"damping_stress_over_sigma3", num(r.damping_stress_ratio)}};
  // Only when set, so that the summaries of the paper's campaigns keep their keys.
  if (r.dt_critical_fraction > 0.0) j["calibration"]["dt_critical_fraction"] = r.dt_critical_fraction;
  if (r.weibull.on())
    j["strength_law"] = {{"weibull_modulus", num(r.weibull.modulus)},
                         {"weibull_reference_diameter_m", num(r.weibull.reference_diameter)},
                         {"size_exponent", num(r.weibull.exponent())}};
  j["bodies"] = r.bodies;
  j["bonds"] = r.bonds;
  j["breaks_total"] = r.breaks;
  j["steps"] = r.steps;
  j["compaction_steps"] = r.compaction_steps;
  j["compaction_converged"] = r.compaction_converged;
  j["wall_seconds"] = num(r.wall_seconds);
  j["state_hash"] = r.state_hash;
  j["warning"] = r.warning;
  j["error"] = r.error;
  // The build that ran it: `breccia merge` refuses to mix builds.
  j["layout_hash"] = hex64(layout_hash());
  j["breccia_version"] = BRECCIA_VERSION_STRING;
  // Atomic: the summary marks a test's folder complete (lib/app/test_unit.hpp).
  write_text_atomic(path, j.dump(2) + "\n");
}


bool complete_table3(const std::string& out_dir) {
  // The campaign's own plan says which tests it has; once each is complete,
  // the merge writes what `breccia run` would have (table3, manifest).
  std::error_code ec;
  if (!fs::exists(out_dir + "/plan.json", ec)) return false;
  const Plan plan = read_plan(out_dir);
  for (const PlannedTest& t : plan.tests)
    if (unit_status(t, path_in(out_dir, t.name, "test name")).state != UnitState::complete) return false;
  merge_campaign(out_dir);
  return true;
}

double paper_phi_deg(char series, double s3) {
  static const double p[4] = {0.5, 1.0, 2.0, 4.0};
  static const double a[4] = {37.6, 36.2, 34.8, 33.4};
  static const double b[4] = {35.0, 27.4, 26.7, 26.1};
  for (int k = 0; k < 4; ++k)
    if (std::fabs(s3 - p[k]) < 1e-9) return series == 'B' ? b[k] : series == 'A' ? a[k] : std::nan("");
  return std::nan("");
}

namespace {

/// A periodic dump: DIR/vtk/NAME_<step>_*.vtp, and DIR/vtk/series.pvd listing
/// every dump in the folder (a resumed test's earlier ones too), so ParaView
/// can follow a running test.
void dump_vtk(const World& w, const std::string& dir, const std::string& name, double dt) {
  const std::string vdir = dir + "/vtk";
  export_vtk(w, vdir, name + "_" + std::to_string(w.step));
  std::vector<std::pair<std::int64_t, std::string>> dumps;
  const std::string pre = name + "_", post = "_bodies.vtp";
  for (const auto& e : fs::directory_iterator(vdir)) {
    const std::string f = e.path().filename().string();
    if (f.size() > pre.size() + post.size() && f.rfind(pre, 0) == 0 && f.ends_with(post)) {
      const std::string mid = f.substr(pre.size(), f.size() - pre.size() - post.size());
      if (!mid.empty() && mid.find_first_not_of("0123456789") == std::string::npos)
        dumps.emplace_back(std::stoll(mid), pre + mid);
    }
  }
  std::sort(dumps.begin(), dumps.end());
  std::vector<PvdEntry> pvd;
  for (const auto& [step, stem] : dumps) {
    int part = 0;
    for (const char* kind : {"_bodies", "_contacts", "_bonds", "_walls", "_centroids"})
      pvd.push_back({static_cast<double>(step) * dt, part++, stem + kind + ".vtp"});
  }
  write_pvd(vdir + "/series.pvd", pvd);
}

// The summary's values from what was tracked. A compaction-only run has no
// friction angle, strain or servo error of shearing: NaN (null in JSON).
void summarise_tracker(const TestTracker& tk, bool shear, bool end_is_peak, TestResult& r) {
  const double none = std::nan("");
  const bool peak = shear && tk.best_sin_phi >= 0.0;
  r.phi_peak_deg = peak ? deg(tk.best_sin_phi) : none;
  r.axial_strain_at_peak = peak ? tk.axial_strain_at_peak : none;
  r.lateral_error_at_peak = peak ? tk.lateral_error_at_peak : none;
  if (peak) r.peak_reached = !end_is_peak;
  r.phi_residual_deg = !shear ? none : tk.n_residual ? deg(tk.sum_residual / tk.n_residual) : r.phi_peak_deg;
  r.volumetric_strain_final = shear ? tk.last_volumetric : none;
  r.max_dilation = shear ? tk.max_dilation : none;
  r.lateral_error_max = shear ? tk.lateral_error_max : none;
  r.lateral_error_mean = !shear ? none : tk.lateral_n ? tk.lateral_sum / tk.lateral_n : 0.0;
  r.bonds_broken_pct_third = shear ? tk.bonds_broken_pct_third : none;
  r.damping_stress_ratio = tk.damping_stress_ratio;
  r.z_initial = tk.z_initial;
  r.z_final = tk.z_final;
}

}  // namespace

TestResult run_test(const BiaxialSpec& spec, bool shear, const std::string& dir, int threads,
                    std::int64_t checkpoint_every, const std::function<void(Stage, double)>& on_progress,
                    const std::string& record_path, std::int64_t record_checkpoint_every,
                    const TestControl& ctl) {
  const auto t_start = std::chrono::steady_clock::now();
  TestResult r;
  r.dir = dir;
  r.name = spec.name;
  r.series = !spec.breakage.enabled ? 'A' : spec.breakage.unbreakable ? 'I' : 'B';
  r.sigma3_mpa = spec.compaction.sigma3 / 1e6;
  r.seed = spec.generation.seed;
  r.stiffness_scale = spec.stiffness_scale;
  r.strength_scale = spec.breakage.enabled ? spec.breakage.strength_scale : 1.0;
  r.dt = spec.step.dt;
  r.dt_critical_fraction = spec.dt_critical_fraction;
  r.weibull = spec.breakage.enabled ? spec.breakage.weibull : WeibullStrength{};
  r.damp_t = spec.step.damp_t;
  r.damp_r = spec.step.damp_r;
  // The dumps are named after the test (from a checkpoint's spec, when
  // resumed): a name that would leave vtk/ is refused before a file is written.
  if (ctl.dump_every > 0) (void)path_in(dir + "/vtk", spec.name, "test name");
  fs::create_directories(dir);
  BiaxialSpec s = spec;
  if (threads > 0) s.step.threads = threads;  // 0: the spec's (the scenario's simulation.threads)
  std::error_code ec;
  if (ctl.resume_from.empty()) fs::remove(dir + "/summary.json", ec);  // a stale one would say the test is done
  // A fresh test, or one resumed from its checkpoint with what was tracked
  // up to it (checkpoint.json beside it).
  std::unique_ptr<BiaxialTest> test_ptr;
  TestTracker tk;
  if (ctl.resume_from.empty()) {
    test_ptr = std::make_unique<BiaxialTest>(s);
  } else {
    if (!record_path.empty()) throw std::invalid_argument("a resumed test cannot write a run record");
    ResumePoint rp = load_resume_point(ctl.resume_from, threads);
    LoadedCheckpoint& c = rp.checkpoint;
    const ProtocolImage p = decode_protocol(c.protocol_blob);
    tk = std::move(rp.tracker);
    test_ptr = std::make_unique<BiaxialTest>(p.spec, std::move(c.world), p.state);
    truncate_curves(dir + "/curves.csv", tk.step);
  }
  BiaxialTest& test = *test_ptr;
  // The dt the test runs (derived from its assembly when the spec says so).
  s.step.dt = r.dt = test.spec().step.dt;
  if (ctl.resume_from.empty()) tk.warning = test.warning();
  r.warning = tk.warning;
  World& w = test.world();
  r.bodies = static_cast<int>(w.bodies.size());
  r.bonds = static_cast<int>(w.bonds.size());
  // A stream, not AtomicFile (rows go out as the test runs): the same check of
  // the path first, so that a fifo or device there is refused, never opened.
  resolve_write_target(dir + "/curves.csv");
  std::ofstream curves(dir + "/curves.csv", ctl.resume_from.empty() ? std::ios::trunc : std::ios::app);
  if (ctl.resume_from.empty()) curves << sample_csv_header() << "\n";
  // Every 0.1 % of axial strain in shear; every 500 steps in compaction.
  const std::int64_t shear_every =
      s.output_every > 0 ? s.output_every
                         : std::max<std::int64_t>(1, std::llround(0.001 / (s.shear.strain_rate * s.step.dt)));
  const std::int64_t comp_every = s.output_every > 0 ? s.output_every : 500;
  const auto sieves = log_spaced_sieves(0.25 * s.generation.d_min, 1.5 * s.generation.d_max, 16);
  if (ctl.resume_from.empty()) tk.before = fragment_grading(w, sieves);
  const double s3 = s.compaction.sigma3;
  // The state at the peak, for the figures: copied (cheap) at each new
  // maximum, compressed when a checkpoint is written and at the end.
  std::unique_ptr<World> peak_world;
  std::string peak_blob;
  bool peak_saved = true;
  if (!ctl.resume_from.empty() && tk.best_sin_phi >= 0.0) {
    LoadedCheckpoint pk = load_checkpoint(dir + "/peak.brc");
    peak_world = std::make_unique<World>(std::move(pk.world));
    peak_blob = std::move(pk.protocol_blob);
  }
  const double wall_before = tk.wall_seconds;
  auto blob = [&] { return encode_protocol({test.spec(), test.state(), shear}); };
  auto save_point = [&](const std::string& path) {
    // In the order a kill (-9, at any instant) needs. The rows and the peak
    // first: a checkpoint on disk must never be ahead of them (a row still in
    // the stream's buffer would be lost; a resumed test re-finds a peak newer
    // than its checkpoint, but cannot recover an older one). Then the
    // tracker, then the checkpoint: a checkpoint is only resumed with a
    // tracker of its step, and a kill between the two runs the test afresh.
    if (!curves.flush()) throw std::runtime_error("cannot write " + dir + "/curves.csv");
    if (peak_world && !peak_saved) {
      save_checkpoint(dir + "/peak.brc", *peak_world, peak_blob);
      peak_saved = true;
    }
    tk.step = w.step;
    tk.wall_seconds = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    save_tracker(tracker_path(path), tk);
    save_checkpoint(path, w, blob());
  };
  const ShearRowSpec row_spec{s3, s.shear.final_strain, s.material.density, s.step.damp_t, s.shear.strain_rate};
  auto note_peak = [&] {
    peak_world = std::make_unique<World>(w);
    peak_blob = blob();
    peak_saved = false;
  };
  std::unique_ptr<RecordWriter> rec;
  if (!record_path.empty()) {
    rec = std::make_unique<RecordWriter>(record_path, w, kRecordHashEvery, record_checkpoint_every, blob());
    journal_protocol_start(*rec, w);
  }
  while (test.state().stage != Stage::done) {
    const Stage st = test.state().stage;
    if (st == Stage::shear && !shear) break;
    const std::int64_t every = st == Stage::shear ? shear_every : comp_every;
    if (test.state().stage_steps % every == 0) {
      const Sample smp = test.sample();
      curves << sample_csv_row(smp) << "\n";
      tk.max_overlap_rel = std::max(tk.max_overlap_rel, smp.max_overlap_rel);
      if (st == Stage::shear && track_shear_row(tk, smp, row_spec)) note_peak();
      if (on_progress) on_progress(st, test.progress());
    }
    // A stop request (a signal) or the step asked for: a checkpoint to resume from.
    if (stop_signal() != 0 || (ctl.stop_at_step >= 0 && w.step >= ctl.stop_at_step)) {
      const std::string ck = dir + "/checkpoint.brc";
      save_point(ck);
      if (rec) rec->close(w);  // the record ends at the stop, with its final hash
      curves.close();
      note_paused(r, w, dir, ck, tk.wall_seconds);
      return r;
    }
    if (checkpoint_every > 0 && w.step > 0 && w.step % checkpoint_every == 0) save_point(dir + "/checkpoint.brc");
    if (ctl.dump_every > 0 && w.step % ctl.dump_every == 0) dump_vtk(w, dir, spec.name, s.step.dt);
    test.step();
    if (rec) journal_protocol_step(*rec, w, test.state().stage != st);
    if (st == Stage::compaction && test.state().stage != Stage::compaction) {
      tk.compaction_steps = w.step;
      tk.compaction_converged = test.state().compaction_converged;
    }
  }
  // A finished test's checkpoint.brc is its end, with its tracker, before the
  // end row: `breccia resume` of it says the test is finished (not that
  // there is no file), and a run killed from here on goes on from the end
  // (the end row tracked again, from the same state and tracker).
  save_point(dir + "/checkpoint.brc");
  // The end row: the end state, of a compaction-only run too (stage 2). It
  // is a row of shearing like the others, so the end-of-test values are its
  // own and the peak may be the end row.
  bool end_is_peak = false;
  {
    Sample smp = test.sample();
    smp.geom.stage = static_cast<int>(Stage::done);
    curves << sample_csv_row(smp) << "\n";
    tk.max_overlap_rel = std::max(tk.max_overlap_rel, smp.max_overlap_rel);
    if (shear) {
      end_is_peak = track_shear_row(tk, smp, row_spec);
      if (end_is_peak) note_peak();
    } else {
      // Compaction only: its end is where shearing would start.
      tk.z_initial = tk.z_final = smp.z;
      tk.damping_stress_ratio = row_spec.damping_stress_ratio(smp.geom.height);
    }
    r.bonds_broken_pct = smp.bonds_broken_pct;
    r.particles_broken_pct = smp.particles_broken_pct;
    r.max_overlap_rel = smp.max_overlap_rel;
  }
  // (appended to on resume, so not through the atomic writer: checked here;
  // a test that fails writes no summary.json, which marks it incomplete)
  curves.close();
  if (!curves) throw std::runtime_error(dir + "/curves.csv: write failed (disk full?)");
  const GradingCurve after = fragment_grading(w, sieves);
  r.marsal_bg = marsal_bg(tk.before, after);
  r.hardin_br = hardin_br(tk.before, after, sieves.front() * 1.0001);
  summarise_tracker(tk, shear, end_is_peak, r);
  if (tk.max_overlap_rel > kOverlapWarnRel) {
    char b[320];
    std::snprintf(b, sizeof b,
                  "%s: contacts overlapped by up to %.3g of the smaller grain's size (max_overlap_rel), above %g: "
                  "the contacts are too soft for this stress (raise material.contact_stiffness_scale)",
                  spec.name.c_str(), tk.max_overlap_rel, kOverlapWarnRel);
    r.warning += (r.warning.empty() ? "" : "; ") + std::string(b);
  }
  r.compaction_steps = tk.compaction_steps;
  r.compaction_converged = tk.compaction_converged;
  r.breaks = static_cast<int>(w.breaks.size());
  for (const auto& e : w.breaks) {
    if (e.mode == BreakMode::tension) ++r.breaks_tension;
    else if (e.mode == BreakMode::compression) ++r.breaks_compression;
    else if (e.mode == BreakMode::shear) ++r.breaks_shear;
  }
  r.steps = w.step;
  r.state_hash = hash_hex(state_hash(w));
  if (rec) {
    // The record ends with its final state in full, so that export and
    // snapshot of the record reach the test's last step.
    if (w.step % record_checkpoint_every != 0) rec->write_checkpoint(w, blob());
    rec->close(w);
  }
  write_breaks_csv(w, dir + "/breaks.csv");
  save_checkpoint(dir + "/final.brc", w, blob());
  if (ctl.dump_every > 0 && w.step % ctl.dump_every != 0) dump_vtk(w, dir, spec.name, s.step.dt);
  if (peak_world && !peak_saved) save_checkpoint(dir + "/peak.brc", *peak_world, peak_blob);
  r.wall_seconds = wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  write_summary(r, dir + "/summary.json");
  return r;
}

std::vector<TestResult> run_campaign(const Scenario& sc, const CampaignOptions& opt) {
  // Plan, run each test, merge: the same files and hashes as `breccia plan`,
  // `breccia run --test` per test and `breccia merge` (docs/cluster.md).
  const Plan plan = make_plan(sc);
  fs::create_directories(opt.out_dir);
  write_plan(plan, opt.out_dir, true);
  struct Job {
    char series;
    double sigma3;
    int seed = 0;
    std::string name;
    TestProgress limits;  ///< the test's step counts (the atomics below hold its progress)
    std::atomic<int> stage{-1};
    std::atomic<double> progress{0.0};
    std::atomic<std::int64_t> compaction_done{0};
    bool crush = false;  ///< a single-grain crush (its progress is its platens' travel)
    bool oedometer = false;  ///< an oedometer test (its progress is its stages)
  };
  std::vector<std::unique_ptr<Job>> jobs;
  for (const auto& t : plan.tests) {
    auto j = std::make_unique<Job>();
    j->series = t.series;
    j->sigma3 = t.sigma3_mpa;
    j->seed = t.seed_index;
    j->name = t.name;
    const BiaxialSpec& sp = t.spec;
    j->limits.compaction_min = sp.compaction.min_steps;
    j->limits.compaction_max = std::max<std::int64_t>(1, sp.compaction.max_steps);
    j->limits.shear_steps = t.shear ? std::llround(sp.shear.final_strain / (sp.shear.strain_rate * sp.step.dt)) : 0;
    j->limits.step_cost = sp.generation.count * expected_bodies_per_grain(sp);
    if (t.is_crush) {
      // A crush's length is not known before its grain splits: each counts
      // alike, by its platen travel.
      j->crush = true;
      j->limits = TestProgress{};
      j->limits.shear_steps = 1000;
    }
    if (t.is_oedometer) {
      // Its stages' lengths are not known before they balance: by stages done.
      j->oedometer = true;
      j->limits = TestProgress{};
      j->limits.shear_steps = static_cast<std::int64_t>(oedometer_targets(t.oedometer.settings).size()) * 20000;
    }
    jobs.push_back(std::move(j));
  }
  std::vector<TestResult> results(jobs.size());
  // The campaign's log (like LAMMPS's log.lammps): what ran, progress every
  // opt.progress_every seconds, each test's result, how it ended.
  std::mutex log_mu;
  resolve_write_target(opt.out_dir + "/breccia.log");  // a regular file only (as curves.csv)
  std::ofstream log(opt.out_dir + "/breccia.log", std::ios::trunc);
  auto log_line = [&](const std::string& line) {
    std::lock_guard lk(log_mu);
    log << line << "\n";
    log.flush();
  };
  log_line("breccia " BRECCIA_VERSION_STRING ": campaign " + sc.name + ", " + std::to_string(jobs.size()) +
           " tests into " + opt.out_dir);
  // Longest first (bodies / dt, then the higher confining pressure: more and
  // deeper contacts make each step dearer, 2.2x from 0.5 to 4 MPa in the
  // literal series B), so that no worker is left alone with a long test at
  // the end. Results keep the campaign's order.
  std::vector<std::size_t> order(jobs.size());
  std::vector<double> cost(jobs.size()), sigma3(jobs.size());
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const BiaxialSpec& sp = plan.tests[k].spec;
    cost[k] = sp.generation.count * expected_bodies_per_grain(sp) / sp.step.dt;
    sigma3[k] = sp.compaction.sigma3;
    order[k] = k;
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return cost[a] != cost[b] ? cost[a] > cost[b] : sigma3[a] > sigma3[b];
  });
  std::atomic<std::size_t> next{0};
  std::atomic<int> workers_left{0};
  TestControl dump_control;
  dump_control.dump_every = opt.dump_every;
  const int nthreads = std::max(1, opt.jobs > 0 ? opt.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  auto worker = [&] {
    // After a stop request the tests not begun yet are still generated, to
    // write a checkpoint at step 0: every test can be resumed the same way.
    for (std::size_t q; (q = next++) < jobs.size();) {
      const std::size_t k = order[q];
      Job& j = *jobs[k];
      const PlannedTest& spec = plan.tests[k];
      const std::string name = spec.name;
      j.stage = 0;
      try {
        std::string record;
        if (!opt.record_path.empty()) {
          // One record per test: FILE itself for a single test, else FILE with
          // the test's name before the extension.
          record = opt.record_path;
          if (jobs.size() > 1) {
            const fs::path p(opt.record_path);
            record = (p.parent_path() / (p.stem().string() + "_" + name + p.extension().string())).string();
          }
        }
        results[k] = run_planned_test(spec, path_in(opt.out_dir, name, "test name"), opt.threads,
                              opt.checkpoint_every > 0 ? opt.checkpoint_every : -1,
                              [&](Stage st, double p) {
                                if (st == Stage::compaction)
                                  j.compaction_done = std::llround(p * static_cast<double>(j.limits.compaction_max));
                                j.stage = static_cast<int>(st);
                                j.progress = p;
                              },
                              // --checkpoint-every sets the record's interval too
                              record, opt.checkpoint_every > 0 ? opt.checkpoint_every : kRecordCheckpointEvery,
                              dump_control);
      } catch (const std::exception& e) {
        results[k].error = e.what();
      }
      results[k].series = j.series;
      results[k].sigma3_mpa = j.sigma3;
      results[k].seed_index = j.seed;
      results[k].name = spec.name;
      const TestResult& r = results[k];
      log_line(name + ": " + (!r.error.empty()       ? "failed: " + r.error
                              : !r.paused_at.empty() ? "stopped at step " + std::to_string(r.steps) + ", checkpoint " +
                                                           r.paused_at
                                                     : "done, " + std::to_string(r.steps) + " steps, state_hash=" +
                                                           r.state_hash));
      j.stage = r.paused_at.empty() ? 2 : 3;  // finished (or failed), or stopped with a checkpoint
    }
    --workers_left;
  };
  const auto t0 = std::chrono::steady_clock::now();
  auto status = [&](bool with_tests) {
    std::vector<TestProgress> tp;
    int done = 0, stopped = 0;
    std::string line;
    for (const auto& j : jobs) {
      TestProgress t = j->limits;
      t.stage = j->stage;
      t.compaction_done = j->compaction_done;
      t.shear_fraction = t.stage == 1 ? j->progress.load() : 0.0;
      tp.push_back(t);
      done += t.stage == 2 ? 1 : 0;
      stopped += t.stage == 3 ? 1 : 0;
      if (with_tests && (t.stage == 0 || t.stage == 1)) {
        // Compaction by its steps (its length is not known in advance), shearing by its strain.
        char b[96];
        if (t.stage == 0)
          std::snprintf(b, sizeof b, " %s:compact step %lld", j->name.c_str(),
                        static_cast<long long>(t.compaction_done));
        else
          std::snprintf(b, sizeof b, " %s:%s %.0f%%", j->name.c_str(),
                        j->crush ? "crush" : j->oedometer ? "stages" : "shear", 100.0 * t.shear_fraction);
        line += b;
      }
    }
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    char head[64];
    std::snprintf(head, sizeof head, "[%d/%zu tests] ", done, jobs.size());
    if (stopped > 0) return head + std::to_string(stopped) + " stopped with a checkpoint";
    return head + time_left_text(el, estimate_steps(tp)) + (line.empty() ? "" : " |" + line.substr(0, 160));
  };
  std::vector<std::thread> pool;
  const int nworkers = std::min<int>(nthreads, static_cast<int>(jobs.size()));
  workers_left = nworkers;
  for (int t = 0; t < nworkers; ++t) pool.emplace_back(worker);
  // A live status line on a terminal; off one, a plain line every
  // progress_every seconds; the same plain line in the log.
  const auto every = std::chrono::duration<double>(opt.progress_every > 0 ? opt.progress_every : 1e9);
  auto last_plain = t0;
  bool live_shown = false;
  while (workers_left > 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(opt.progress ? 500 : 50));
    if (workers_left == 0) break;
    if (opt.progress) {
      std::fprintf(stderr, "\r\033[K%s", status(true).c_str());
      std::fflush(stderr);
      live_shown = true;
    }
    if (std::chrono::steady_clock::now() - last_plain >= every) {
      last_plain = std::chrono::steady_clock::now();
      const std::string line = status(true);
      if (opt.plain_progress) std::fprintf(stderr, "breccia: %s\n", line.c_str());
      log_line(line);
    }
  }
  if (live_shown) std::fprintf(stderr, "\r\033[K%s\n", status(false).c_str());
  for (auto& t : pool) t.join();
  const bool complete = std::all_of(results.begin(), results.end(), [](const TestResult& r) {
    return r.paused_at.empty();
  });
  if (!complete) {
    log_line(std::string("stopped") + (stop_signal() ? " by signal " + std::to_string(stop_signal()) : "") +
             " after " + std::to_string(static_cast<long long>(
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count())) +
             " s: no table3 (the campaign is not complete)");
    return results;
  }
  // Table 3 is of friction angles: a campaign without shearing has none.
  // (merge: the same files as `breccia merge`, docs/cluster.md)
  if (sc.shear) merge_campaign(opt.out_dir);
  log_line("finished in " + std::to_string(static_cast<long long>(std::llround(
                                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()))) +
           " s" + (sc.test == TestKind::crush       ? ": " + opt.out_dir + "/crush.md"
                   : sc.test == TestKind::oedometer ? ": " + opt.out_dir + "/oedometer.md"
                   : sc.shear                  ? ": " + opt.out_dir + "/table3.md"
                                               : std::string()));
  return results;
}

}  // namespace breccia
