// breccia plan [SCENARIO.toml] --out DIR: the campaign as one spec file per
// test and a manifest (lib/app/plan.hpp), for `breccia run --test` on each (in
// Snakemake jobs, SLURM array tasks, by hand) and `breccia merge DIR`.
#include <cstdio>

#include "commands.hpp"
#include "app/path_name.hpp"
#include "app/plan.hpp"
#include "app/scenario.hpp"

namespace breccia::cli {

void add_plan(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("plan", "write one test spec per test of a campaign, and its manifest "
                                         "(docs/cluster.md)");
  struct Opts {
    std::string scenario, out, simd;  // "": as the scenario says
    std::vector<std::string> series;
    std::vector<double> sigma3;
    bool quick = false, literal = false, force = false;
    int seeds = 0, first_seed = 0;
    std::int64_t checkpoint_every = -1;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("scenario", o->scenario, "scenario TOML file (default: embedded examples/paper.toml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "plan folder (default: results/<scenario name>)");
  cmd->add_flag("--force", o->force, "replace a plan of another scenario or build in --out");
  cmd->add_option("--series", o->series, "series to plan: A, B, B-inf (repeatable)")
      ->check(CLI::IsMember({"A", "B", "B-inf"}));
  cmd->add_option("--seeds", o->seeds, "independent samples per test")->check(CLI::Range(1, 1000));
  cmd->add_option("--first-seed", o->first_seed, "number of the first sample (1-based)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_flag("--literal", o->literal, "the paper's Tables 1-2 read literally (examples/paper_literal.toml)");
  cmd->add_option("--sigma3", o->sigma3, "confining pressure in MPa (repeatable)")->check(CLI::PositiveNumber);
  cmd->add_flag("--quick", o->quick, "a smaller, shorter version of the same campaign");
  cmd->add_option("--checkpoint-every", o->checkpoint_every, "steps between checkpoints of each test")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--simd", o->simd, "narrow-phase kernel (default: simulation.simd)")->check(CLI::IsMember({"auto", "scalar", "avx2", "avx512"}));
  cmd->callback([o, &exit_code] {
    // The same scenario as `breccia run` with these options.
    Scenario sc = campaign_scenario({o->scenario, o->literal, o->quick, o->series, o->seeds, o->first_seed,
                                     o->sigma3, o->simd});
    if (o->checkpoint_every >= 0) sc.checkpoint_every = o->checkpoint_every;
    if (o->out.empty()) o->out = path_in("results", sc.name, "the scenario's name");
    const Plan plan = make_plan(sc);
    write_plan(plan, o->out, o->force);
    std::printf("plan: %zu tests of %s (scenario hash %s) in %s\n", plan.tests.size(), sc.name.c_str(),
                plan.scenario_hash.c_str(), o->out.c_str());
    std::printf("run each: breccia run --test %s/specs/NAME.json (list: %s/tests.txt); then: breccia merge %s\n",
                o->out.c_str(), o->out.c_str(), o->out.c_str());
    exit_code = 0;
  });
}

}  // namespace breccia::cli
