// breccia calibrate [SCENARIO.toml]: fits s_k on series A and then lambda on
// series B (lib/app/calibrate.hpp), writes calibration.json and calibrated.toml.
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "commands.hpp"
#include "app/calibrate.hpp"
#include "app/scenario.hpp"

namespace breccia::cli {

void add_calibrate(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("calibrate", "fit the contact stiffness scale on series A, then the bond "
                                              "stiffness ratio lambda on series B (docs/validation.md)");
  struct Opts {
    std::string scenario, out;
    int jobs = 0, threads = 0, max_evals = 8, seeds = 0;  // threads 0: the scenario's
    bool quick = false, only_sk = false, only_lambda = false, plan_only = false, cont = false;
    std::vector<double> sk_bracket, lambda_bracket;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("scenario", o->scenario, "scenario TOML file (default: the embedded examples/paper.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "output folder (default: results/calibration, or results/calibration-quick)");
  cmd->add_option("--jobs", o->jobs, "tests run at once (default: cores)")->check(CLI::Range(0, 256));
  cmd->add_option("--threads", o->threads, "OpenMP threads per test (default: simulation.threads)")->check(CLI::Range(1, 256));
  cmd->add_option("--max-evals", o->max_evals, "evaluations per parameter, bracket ends included")
      ->check(CLI::Range(2, 100));
  cmd->add_option("--seeds", o->seeds, "samples per test, averaged (default: the scenario's)")->check(CLI::Range(1, 100));
  cmd->add_flag("--quick", o->quick, "small samples, 4x rate, 5 % strain: a check of the machinery (minutes)");
  cmd->add_flag("--only-sk", o->only_sk, "fit the contact stiffness scale only");
  cmd->add_flag("--only-lambda", o->only_lambda, "fit lambda only (s_k as in the scenario)");
  cmd->add_flag("--plan-only", o->plan_only,
                "run no test: merge the batches that are complete, plan the next one and stop (exit 3); run it "
                "with Snakemake, SLURM or breccia run --test, then call again (docs/cluster.md)");
  cmd->add_flag("--continue", o->cont, "merge the batches that are complete instead of running them again");
  cmd->add_option("--sk-bracket", o->sk_bracket, "bracket of s_k: LO HI")->expected(2);
  cmd->add_option("--lambda-bracket", o->lambda_bracket, "bracket of lambda: LO HI")->expected(2);
  cmd->callback([o, &exit_code] {
    std::string text, origin;
    if (o->scenario.empty()) {
      text = std::string(paper_scenario_toml());
      origin = "<embedded paper.toml>";
    } else {
      text = read_scenario_text(o->scenario);
      origin = o->scenario;
    }
    parse_scenario(text, origin);  // a bad scenario fails here, before any run
    CalibrationOptions opt;
    opt.out_dir = !o->out.empty() ? o->out : o->quick ? "results/calibration-quick" : "results/calibration";
    opt.jobs = o->jobs;
    opt.threads = o->threads;
    opt.max_evals = o->max_evals;
    opt.seeds = o->seeds;
    opt.progress = isatty(STDERR_FILENO);
    opt.plan_only = o->plan_only;
    opt.reuse_complete = o->cont;
    opt.stages = default_calibration_stages();
    if (o->only_sk) opt.stages[1].run = false;
    if (o->only_lambda) opt.stages[0].run = false;
    for (auto [b, st] : {std::pair{&o->sk_bracket, &opt.stages[0]}, std::pair{&o->lambda_bracket, &opt.stages[1]}})
      if (!b->empty()) {
        if (!((*b)[0] > 0.0 && (*b)[1] > (*b)[0]))
          throw CLI::ValidationError("bracket", "must be two numbers 0 < LO < HI");
        st->lo = (*b)[0];
        st->hi = (*b)[1];
      }
    opt.log = [](const std::string& s) {
      std::fprintf(stderr, "\r\033[Kcalibrate: %s\n", s.c_str());
      std::fflush(stderr);
    };
    const CalibrationReport rep = calibrate(text, origin, o->quick, opt);
    if (!rep.pending_dir.empty()) {
      std::printf("calibrate: next batch: %zu tests planned in %s\n", rep.pending_tests, rep.pending_dir.c_str());
      std::printf("run them (snakemake -s workflow/Snakefile --config out=%s breccia=..., or breccia run --test "
                  "for each line of %s/tests.txt), then run this command again\n",
                  rep.pending_dir.c_str(), rep.pending_dir.c_str());
      exit_code = 3;
      return;
    }
    int unmet = 0;
    for (const auto& out : rep.outcomes) {
      std::printf("%s = %.6g: response %.2f deg, target %.2f +- %.2f deg: %s (%s)\n", out.parameter.c_str(),
                  out.value, out.response, out.target, out.tolerance, out.converged ? "fitted" : "NOT fitted",
                  out.note.c_str());
      unmet += out.converged ? 0 : 1;
    }
    std::printf("calibration: %s/calibration.json, %s/calibrated.toml (%zu evaluations)\n", opt.out_dir.c_str(),
                opt.out_dir.c_str(), rep.evals.size());
    // Not fitting is a result (the gap is reported), not a failure of the command.
    exit_code = 0;
    (void)unmet;
  });
}

}  // namespace breccia::cli
