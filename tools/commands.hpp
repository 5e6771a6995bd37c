// The `breccia` CLI: one file per subcommand, each registering itself here.
#pragma once
#include <CLI/CLI.hpp>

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

}  // namespace breccia::cli
