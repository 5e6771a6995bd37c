#include "io/campaign.hpp"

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
#include "io/checkpoint.hpp"
#include "io/file_io.hpp"
#include "io/protocol_blob.hpp"
#include "io/protocol_calls.hpp"
#include "io/merge.hpp"
#include "io/plan.hpp"
#include "io/record.hpp"
#include "io/safe_write.hpp"
#include "io/state_hash.hpp"
#include "io/table3.hpp"
#include "io/test_unit.hpp"
#include "measure/fragments.hpp"
#include "measure/grading.hpp"

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace breccia {
namespace {

double deg(double sin_phi) { return std::asin(std::clamp(sin_phi, -1.0, 1.0)) * 180.0 / std::numbers::pi; }

// Grading by fragment (equivalent diameter, area) on log-spaced sieves.
GradingCurve fragment_grading(const World& w, std::span<const double> sieves) {
  const Fragments fr = world_fragments(w);
  const auto area = fragment_areas(fr, w.bodies.area);
  std::vector<GradingItem> items;
  for (const double a : area) items.push_back({equivalent_diameter(a), a});
  return grading_curve(items, sieves);
}

void write_breaks(const World& w, const std::string& path) {
  AtomicFile f(path);
  f << "step,time_s,bond,base,body_i,body_j,mode,sigma_tension_pa,sigma_compression_pa,tau_pa,sigma_n_pa\n";
  static const char* mode[] = {"none", "tension", "compression", "shear"};
  char buf[512];
  for (const auto& e : w.breaks) {
    std::snprintf(buf, sizeof buf, "%lld,%.9g,%d,%d,%d,%d,%s,%.9g,%.9g,%.9g,%.9g\n", static_cast<long long>(e.step),
                  e.time, e.bond, e.base, e.i, e.j, mode[static_cast<int>(e.mode) & 3], e.sigma_tension,
                  e.sigma_compression, e.tau, e.sigma_n);
    f << buf;
  }
  f.commit();
}

// JSON numbers cannot be NaN or infinite: those are written as null.
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

void write_summary(const TestResult& r, const std::string& path) {
  nlohmann::json j;
  j["name"] = r.name;
  j["series"] = series_name(r.series);
  j["sigma3_mpa"] = num(r.sigma3_mpa);
  j["seed_index"] = r.seed_index;
  j["seed"] = r.seed;
  j["phi_peak_deg"] = num(r.phi_peak_deg);
  j["axial_strain_at_peak"] = num(r.axial_strain_at_peak);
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
  // Atomic: the summary marks a test's folder complete (lib/io/test_unit.hpp).
  write_text_atomic(path, j.dump(2) + "\n");
}

double paper_phi_deg(char series, double s3) {
  static const double p[4] = {0.5, 1.0, 2.0, 4.0};
  static const double a[4] = {37.6, 36.2, 34.8, 33.4};
  static const double b[4] = {35.0, 27.4, 26.7, 26.1};
  for (int k = 0; k < 4; ++k)
    if (std::fabs(s3 - p[k]) < 1e-9) return series == 'B' ? b[k] : series == 'A' ? a[k] : std::nan("");
  return std::nan("");
}

TestResult run_test(const BiaxialSpec& spec, bool shear, const std::string& dir, int threads,
                    std::int64_t checkpoint_every, const std::function<void(Stage, double)>& on_progress,
                    const std::string& record_path, std::int64_t record_checkpoint_every) {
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
  r.damp_t = spec.step.damp_t;
  r.damp_r = spec.step.damp_r;
  fs::create_directories(dir);
  BiaxialSpec s = spec;
  s.step.threads = threads;
  BiaxialTest test(s);
  r.warning = test.warning();
  World& w = test.world();
  r.bodies = static_cast<int>(w.bodies.size());
  r.bonds = static_cast<int>(w.bonds.size());
  // Whole or not at all (io/safe_write.hpp): a test that fails leaves no
  // curves.csv that looks like a finished one.
  AtomicFile curves(dir + "/curves.csv");
  curves << sample_csv_header() << "\n";
  // Every 0.1 % of axial strain in shear; every 500 steps in compaction.
  const std::int64_t shear_every =
      s.output_every > 0 ? s.output_every
                         : std::max<std::int64_t>(1, std::llround(0.001 / (s.shear.strain_rate * s.step.dt)));
  const std::int64_t comp_every = s.output_every > 0 ? s.output_every : 500;
  const auto sieves = log_spaced_sieves(0.25 * s.generation.d_min, 1.5 * s.generation.d_max, 16);
  const GradingCurve before = fragment_grading(w, sieves);
  double best = -1.0, sum_res = 0.0, max_dil = 0.0, last_vol = 0.0;
  int n_res = 0;
  bool first_shear = true, first_row_done = false;
  double lat_sum = 0.0;
  int lat_n = 0;
  const double s3 = s.compaction.sigma3;
  // The state at the peak, for the figures: copied (cheap) at each new
  // maximum, compressed once at the end.
  std::unique_ptr<World> peak_world;
  std::string peak_blob;
  auto blob = [&] { return encode_protocol({test.spec(), test.state(), shear}); };
  std::unique_ptr<RecordWriter> rec;
  if (!record_path.empty()) {
    if (s.boundary.kind == BoundaryKind::flexible)
      throw std::invalid_argument("--record: a run record needs boundary.kind = \"walls\" (the flexible "
                                  "boundary changes its loads every step, which the record does not journal)");
    rec = std::make_unique<RecordWriter>(record_path, w, kRecordHashEvery, record_checkpoint_every, blob());
  }
  while (test.state().stage != Stage::done) {
    const Stage st = test.state().stage;
    if (st == Stage::shear && !shear) break;
    const std::int64_t every = st == Stage::shear ? shear_every : comp_every;
    if (test.state().stage_steps % every == 0) {
      const Sample smp = test.sample();
      curves << sample_csv_row(smp) << "\n";
      if (st == Stage::shear) {
        if (first_shear) {
          r.z_initial = smp.z;
          first_shear = false;
        }
        const double e = smp.geom.axial_strain;
        const double lat = std::fabs(smp.geom.sxx_boundary - s3) / s3;
        if (first_row_done) {
          r.lateral_error_max = std::max(r.lateral_error_max, lat);
          lat_sum += lat;
          ++lat_n;
        } else {
          // Height at the start of shearing, for the damping-stress estimate.
          r.damping_stress_ratio =
              s.material.density * s.step.damp_t * s.shear.strain_rate * smp.geom.height * smp.geom.height / 8.0 / s3;
          first_row_done = true;
        }
        if (e <= s.shear.final_strain / 3.0) r.bonds_broken_pct_third = smp.bonds_broken_pct;
        // Compression peaks only: with stiff contacts the first samples of
        // shearing can have the lateral stress above the axial one.
        if (smp.geom.syy_boundary > smp.geom.sxx_boundary && smp.sin_phi_boundary > best) {
          best = smp.sin_phi_boundary;
          r.lateral_error_at_peak = lat;
          r.axial_strain_at_peak = e;
          peak_world = std::make_unique<World>(w);
          peak_blob = blob();
        }
        if (e >= 0.9 * s.shear.final_strain) {
          sum_res += smp.sin_phi_boundary;
          ++n_res;
        }
        max_dil = std::min(max_dil, smp.geom.volumetric_strain);
        last_vol = smp.geom.volumetric_strain;
        r.z_final = smp.z;
      }
      if (on_progress) on_progress(st, test.progress());
    }
    if (checkpoint_every > 0 && w.step > 0 && w.step % checkpoint_every == 0)
      save_checkpoint(dir + "/checkpoint.brc", w, blob());
    test.step();
    if (rec) {
      // A stage change edits walls and friction outside the step: journal it.
      if (test.state().stage != st) rec->record_call(w.step, kCallProtocolState, encode_protocol_state(w));
      rec->after_step(w, {});
    }
    if (st == Stage::compaction && test.state().stage != Stage::compaction) {
      r.compaction_steps = w.step;
      r.compaction_converged = test.state().compaction_converged;
    }
  }
  {
    const Sample smp = test.sample();
    curves << sample_csv_row(smp) << "\n";
    r.bonds_broken_pct = smp.bonds_broken_pct;
    r.particles_broken_pct = smp.particles_broken_pct;
    r.max_overlap_rel = smp.max_overlap_rel;
  }
  curves.commit();
  const GradingCurve after = fragment_grading(w, sieves);
  r.marsal_bg = marsal_bg(before, after);
  r.hardin_br = hardin_br(before, after, sieves.front() * 1.0001);
  r.phi_peak_deg = best >= 0.0 ? deg(best) : 0.0;
  r.phi_residual_deg = n_res ? deg(sum_res / n_res) : r.phi_peak_deg;
  r.volumetric_strain_final = last_vol;
  r.lateral_error_mean = lat_n ? lat_sum / lat_n : 0.0;
  r.max_dilation = max_dil;
  r.breaks = static_cast<int>(w.breaks.size());
  for (const auto& e : w.breaks) {
    if (e.mode == BreakMode::tension) ++r.breaks_tension;
    else if (e.mode == BreakMode::compression) ++r.breaks_compression;
    else if (e.mode == BreakMode::shear) ++r.breaks_shear;
  }
  r.steps = w.step;
  r.state_hash = hash_hex(state_hash(w));
  if (rec) rec->close();
  write_breaks(w, dir + "/breaks.csv");
  save_checkpoint(dir + "/final.brc", w, blob());
  if (peak_world) save_checkpoint(dir + "/peak.brc", *peak_world, peak_blob);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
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
    std::atomic<int> stage{0};
    std::atomic<double> progress{0.0};
    std::atomic<bool> done{false};
  };
  std::vector<std::unique_ptr<Job>> jobs;
  for (const auto& t : plan.tests) {
    auto j = std::make_unique<Job>();
    j->series = t.series;
    j->sigma3 = t.sigma3_mpa;
    j->seed = t.seed_index;
    jobs.push_back(std::move(j));
  }
  std::vector<TestResult> results(jobs.size());
  std::atomic<std::size_t> next{0};
  const int nthreads = std::max(1, opt.jobs > 0 ? opt.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  auto worker = [&] {
    for (std::size_t k; (k = next++) < jobs.size();) {
      Job& j = *jobs[k];
      const PlannedTest& spec = plan.tests[k];
      const std::string name = spec.name;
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
        results[k] = run_planned_test(spec, opt.out_dir + "/" + name, opt.threads,
                              opt.checkpoint_every > 0 ? opt.checkpoint_every : -1,
                              [&](Stage st, double p) {
                                j.stage = static_cast<int>(st);
                                j.progress = p;
                              },
                              // --checkpoint-every sets the record's interval too
                              record, opt.checkpoint_every > 0 ? opt.checkpoint_every : kRecordCheckpointEvery);
      } catch (const std::exception& e) {
        results[k].error = e.what();
      }
      results[k].series = j.series;
      results[k].sigma3_mpa = j.sigma3;
      results[k].seed_index = j.seed;
      results[k].name = spec.name;
      j.done = true;
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min<int>(nthreads, static_cast<int>(jobs.size())); ++t) pool.emplace_back(worker);
  if (opt.progress) {
    // A live status line: each test's stage and progress, and the time left
    // estimated from the mean progress so far.
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      double sum = 0.0;
      int done = 0;
      std::string line;
      for (const auto& j : jobs) {
        const double p = j->done ? 1.0 : (j->stage == 1 ? 0.1 + 0.9 * j->progress : 0.1 * j->progress);
        sum += p;
        done += j->done ? 1 : 0;
        if (!j->done && (j->stage > 0 || j->progress > 0)) {
          char b[64];
          std::snprintf(b, sizeof b, " %s_%g%s:%s %.0f%%", series_name(j->series), j->sigma3,
                        sc.seeds > 1 || sc.first_seed > 0 ? ("s" + std::to_string(j->seed + 1)).c_str() : "",
                        j->stage == 1 ? "shear" : "compact", 100.0 * j->progress);
          line += b;
        }
      }
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double frac = sum / static_cast<double>(jobs.size());
      const double left = frac > 0.01 ? el * (1.0 - frac) / frac : 0.0;
      std::fprintf(stderr, "\r\033[K[%d/%zu tests] %.0f s, ~%.0f s left |%s", done, jobs.size(), el, left,
                   line.substr(0, 160).c_str());
      std::fflush(stderr);
      if (done == static_cast<int>(jobs.size())) break;
    }
    std::fprintf(stderr, "\n");
  }
  for (auto& t : pool) t.join();
  merge_campaign(opt.out_dir);
  return results;
}

}  // namespace breccia
