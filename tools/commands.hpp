// The `breccia` CLI: one file per subcommand, each registering itself here.
#pragma once
#include <CLI/CLI.hpp>

#include "app/scenario.hpp"

namespace breccia {
struct TestResult;
}

namespace breccia::cli {

// Each adds its subcommand to `app`; the callback runs it and sets `exit_code`.
void add_run(CLI::App& app, int& exit_code);      // cmd_run.cpp
void add_resume(CLI::App& app, int& exit_code);   // cmd_resume.cpp
void add_inspect(CLI::App& app, int& exit_code);  // cmd_inspect.cpp
void add_replay(CLI::App& app, int& exit_code);   // cmd_replay.cpp
void add_diff(CLI::App& app, int& exit_code);     // cmd_diff.cpp
void add_export(CLI::App& app, int& exit_code);   // cmd_export.cpp
void add_plot(CLI::App& app, int& exit_code);     // cmd_plot.cpp
void add_snapshot(CLI::App& app, int& exit_code); // cmd_snapshot.cpp
void add_calibrate(CLI::App& app, int& exit_code); // cmd_calibrate.cpp
void add_table3(CLI::App& app, int& exit_code);    // cmd_table3.cpp
void add_plan(CLI::App& app, int& exit_code);      // cmd_plan.cpp
void add_merge(CLI::App& app, int& exit_code);     // cmd_merge.cpp

/// `breccia run --test SPEC` (cmd_run_test.cpp): runs one planned test; the exit code.
/// `checkpoint_every` < 0: the planned interval.
int run_test_spec(const CLI::App& run_cmd, const std::string& spec, const std::string& out, int threads, bool force,
                  const std::string& record, std::int64_t checkpoint_every);

// cmd_run_crush.cpp: a crush campaign's lines, tables and figures at the end
// of `breccia run` (the exit code), and one grain's line.
int finish_crush_run(const std::vector<TestResult>& results, const std::string& out);
void print_crush_result(const TestResult& r);

// cmd_run_oedometer.cpp: the same for an oedometer campaign, and one test's line.
int finish_oedometer_run(const std::vector<TestResult>& results, const std::string& out);
void print_oedometer_result(const TestResult& r);

// cli_conventions.cpp: option checks with readable messages, the command
// closest to a mistyped one ("" if none is within 2 edits), the --version text.
/// What the command line chose of a campaign (run and plan share it).
struct CampaignChoice {
  std::string scenario;  ///< a TOML file, or "" for the embedded campaign
  bool literal = false, quick = false;
  std::vector<std::string> series;
  int seeds = 0, first_seed = 0;  ///< 0: the scenario's
  std::vector<double> sigma3;
  std::string simd;  ///< "": the scenario's simulation.simd
};
/// The scenario that choice runs (campaign_scenario.cpp); throws
/// CLI::ValidationError for a scenario given with --literal.
Scenario campaign_scenario(const CampaignChoice& c);

CLI::Validator positive_number(const std::string& unit = "");
CLI::Validator non_negative_integer();
std::string closest_command(const CLI::App& app, const std::string& word);
std::string build_description();
/// A usage error (exit 2) unless the folder `path` would be written into
/// exists or is `created`, the folder the command makes before writing it.
void require_parent_folder(const std::string& path, const std::string& option, const std::string& created = {});

// stop_signals.cpp: SIGINT/SIGTERM ask running tests to stop with a checkpoint.
void install_stop_handlers();
/// 128 + the signal that asked to stop (130 SIGINT, 143 SIGTERM), 0 if none did.
int stop_exit_code();

}  // namespace breccia::cli
