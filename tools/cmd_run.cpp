// breccia run [SCENARIO.toml]: a campaign of biaxial tests; with no scenario,
// the paper's calibrated campaign embedded in the program (--literal: the
// paper's tables read literally).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

#include "commands.hpp"
#include "app/campaign.hpp"
#include "app/path_name.hpp"
#include "app/scenario.hpp"
#include "app/test_lock.hpp"

namespace breccia::cli {

void add_run(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("run", "run a scenario (default: the paper's campaign)");
  struct Opts {
    std::string scenario, out, record, simd, test;  // simd "", threads 0: as the scenario says
    int threads = 0, jobs = 0;
    std::vector<std::string> series;
    std::vector<double> sigma3;
    bool quick = false, literal = false, force = false;
    int seeds = 0, first_seed = 0;
    std::int64_t checkpoint_every = 0;
    double progress_every = 30.0;
    std::int64_t dump_every = 0;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("scenario", o->scenario, "scenario TOML file (default: embedded examples/paper.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "output folder (default: results/<scenario name>)");
  cmd->add_flag("--force", o->force, "write into an output folder that already holds results");
  cmd->add_option("--threads", o->threads, "OpenMP threads per test (default: simulation.threads)")->check(CLI::Range(1, 256));
  cmd->add_option("--jobs", o->jobs, "tests run at once (default: cores)")->check(CLI::Range(0, 256));
  cmd->add_option("--series", o->series, "series to run: A, B, B-inf (repeatable)")
      ->check(CLI::IsMember({"A", "B", "B-inf"}));
  cmd->add_option("--seeds", o->seeds, "independent samples per test (mean and sd in table3.md)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--first-seed", o->first_seed,
                  "number of the first sample (1-based): run samples K..K+seeds-1, e.g. to add samples later")
      ->check(CLI::Range(1, 1000000));
  cmd->add_flag("--literal", o->literal, "the paper's Tables 1-2 read literally (examples/paper_literal.toml)");
  cmd->add_option("--sigma3", o->sigma3, "confining pressure in MPa (repeatable)")->check(positive_number("MPa"));
  cmd->add_flag("--quick", o->quick, "a smaller, shorter version of the same campaign (~30 s)");
  cmd->add_option("--record", o->record, "write a run record of the run");
  cmd->add_option("--checkpoint-every", o->checkpoint_every, "steps between checkpoints")->check(non_negative_integer());
  cmd->add_option("--progress-every", o->progress_every,
                  "seconds between progress lines off a terminal and in OUT/breccia.log")
      ->check(CLI::Range(0.01, 1e6))->capture_default_str();
  cmd->add_option("--dump-every", o->dump_every,
                  "VTK of the state every N steps and at the end, OUT/<test>/vtk/ with series.pvd (ParaView)")
      ->check(non_negative_integer());
  cmd->add_option("--test", o->test, "run exactly one test from its spec file (breccia plan; docs/cluster.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--simd", o->simd, "narrow-phase kernel (default: simulation.simd)")->check(CLI::IsMember({"auto", "scalar", "avx2", "avx512"}));
  cmd->callback([o, cmd, &exit_code] {
    if (!o->test.empty()) {
      exit_code = run_test_spec(*cmd, o->test, o->out, o->threads, o->force, o->record,
                                cmd->count("--checkpoint-every") ? o->checkpoint_every : -1);
      return;
    }
    Scenario sc = campaign_scenario({o->scenario, o->literal, o->quick, o->series, o->seeds, o->first_seed,
                                     o->sigma3, o->simd});
    if (sc.test == TestKind::oedometer && o->dump_every > 0)
      throw CLI::ValidationError("--dump-every", "is not for an oedometer campaign: export a test's state with "
                                                 "breccia export OUT/<test>/final.brc --vtk DIR");
    if (sc.test == TestKind::crush && o->dump_every > 0)
      throw CLI::ValidationError("--dump-every", "is not for a crush campaign: export a grain's state with "
                                                 "breccia export OUT/<grain>/final.brc --vtk DIR");
    // Each scenario gets its own folder, so that one run never overwrites another's.
    if (o->out.empty()) o->out = path_in("results", sc.name, "the scenario's name");
    require_parent_folder(o->record, "--record", o->out);
    // One campaign at a time in OUT, held to the last table and figure: a
    // second `run --force` while one runs is refused before it writes
    // plan.json or the log (the tests' own folders have their own locks).
    std::filesystem::create_directories(o->out);
    const TestFolderLock campaign_lock(o->out);
    std::error_code ec;
    for (const char* f : {"table3.csv", "breccia.log"})
      if (!o->force && std::filesystem::exists(o->out + "/" + f, ec))
        throw CLI::ValidationError("--out", o->out + " already holds a campaign's results (" + f + "): choose "
                                   "another --out, or add --force to write over them");
    CampaignOptions opt;
    opt.out_dir = o->out;
    opt.jobs = o->jobs;
    opt.threads = o->threads;
    opt.progress = isatty(STDERR_FILENO);
    opt.plain_progress = !opt.progress;
    opt.progress_every = o->progress_every;
    opt.record_path = o->record;
    opt.checkpoint_every = o->checkpoint_every;
    opt.dump_every = o->dump_every;
    install_stop_handlers();
    const auto res = run_campaign(sc, opt);
    int failed = 0;
    if (stop_exit_code() != 0) {
      // Stopped by a signal: how to go on, test by test.
      std::string finished;
      for (const auto& r : res)
        if (r.paused_at.empty()) finished += (finished.empty() ? "" : ", ") + r.name;
      std::fprintf(stderr, "breccia: stopped by signal %d%s; to go on:\n", stop_exit_code() - 128,
                   finished.empty() ? "" : ("; finished: " + finished).c_str());
      for (const auto& r : res)
        if (!r.paused_at.empty()) std::fprintf(stderr, "  breccia resume %s\n", r.paused_at.c_str());
      exit_code = stop_exit_code();
      return;
    }
    if (sc.test == TestKind::crush) {
      exit_code = finish_crush_run(res, o->out);
      return;
    }
    if (sc.test == TestKind::oedometer) {
      exit_code = finish_oedometer_run(res, o->out);
      return;
    }
    for (const auto& r : res) {
      if (!r.error.empty()) {
        std::fprintf(stderr, "breccia: test %s failed: %s\n", r.name.c_str(), r.error.c_str());
        ++failed;
        continue;
      }
      if (!r.warning.empty()) std::fprintf(stderr, "breccia: warning: %s\n", r.warning.c_str());
      if (!r.compaction_converged)
        std::fprintf(stderr, "breccia: warning: test %s: compaction stopped at max_steps before reaching "
                     "sigma3 within tolerance (raise compaction.max_steps)\n", r.name.c_str());
      if (!sc.shear) {
        // Compaction only: no friction angle to report.
        std::printf("%s: compacted to %g MPa%s, %lld steps, %.1f s, state_hash=%s\n", r.name.c_str(), r.sigma3_mpa,
                    r.compaction_converged ? "" : " (not converged)", static_cast<long long>(r.steps),
                    r.wall_seconds, r.state_hash.c_str());
        continue;
      }
      const double paper = paper_phi_deg(r.series, r.sigma3_mpa);
      char pp[32] = "no paper value";
      if (std::isfinite(paper)) std::snprintf(pp, sizeof pp, "paper %.1f", paper);
      std::printf("%s: phi_peak=%.2f deg (%s) at strain %.4f%s, bonds broken %.2f %%, %lld steps, %.1f s, "
                  "state_hash=%s\n",
                  r.name.c_str(), r.phi_peak_deg, pp, r.axial_strain_at_peak, peak_remark(r), r.bonds_broken_pct,
                  static_cast<long long>(r.steps), r.wall_seconds, r.state_hash.c_str());
    }
    if (sc.shear) std::printf("results: %s/table3.md, %s/table3.csv\n", o->out.c_str(), o->out.c_str());
    else std::printf("results: %s/<test>/curves.csv, final.brc (compaction only: no table3)\n", o->out.c_str());
    if (res.size() == 1 && res[0].error.empty()) std::printf("state_hash=%s\n", res[0].state_hash.c_str());
    exit_code = failed ? 1 : 0;
  });
}

}  // namespace breccia::cli
