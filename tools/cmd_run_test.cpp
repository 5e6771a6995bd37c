// breccia run --test SPEC: runs exactly one planned test (lib/app/plan.hpp)
// into its own folder, DIR/NAME beside the plan's specs/ (or --out).
#include <cstdio>
#include <filesystem>

#include "commands.hpp"
#include "app/path_name.hpp"
#include "app/plan.hpp"
#include "app/test_unit.hpp"

namespace fs = std::filesystem;

namespace breccia::cli {

int run_test_spec(const CLI::App& cmd, const std::string& spec_path, const std::string& out, int threads, bool force,
                  const std::string& record, std::int64_t checkpoint_every) {
  // The spec is the whole test: options that would change it are refused.
  for (const char* opt : {"scenario", "--series", "--seeds", "--first-seed", "--literal", "--sigma3", "--quick",
                          "--simd", "--jobs"})
    if (cmd.count(opt) > 0)
      throw CLI::ValidationError(opt, "--test runs the test as planned: give no scenario or campaign option with "
                                      "it (plan again to change the test)");
  const PlannedTest t = read_test_spec(spec_path);
  if (t.layout_hash != build_layout_hash())
    throw std::runtime_error(spec_path + " was planned by a build with state layout " + t.layout_hash +
                             "; this build's is " + build_layout_hash() + ": plan again with this build");
  if (t.version != build_version())
    throw std::runtime_error(spec_path + " was planned by breccia " + t.version + "; this is breccia " +
                             build_version() + ": plan again with this build");
  // DIR/specs/NAME.json runs into DIR/NAME; a spec elsewhere, beside itself.
  fs::path where = fs::path(spec_path).parent_path();
  if (where.filename() == "specs") where = where.parent_path();
  const std::string dir = !out.empty() ? out : path_in(where.string(), t.name, "test name");
  require_parent_folder(record, "--record", dir);
  const UnitStatus st = unit_status(t, dir);
  if (!force && st.state == UnitState::complete) {
    std::printf("%s: complete in %s (summary.json): nothing to do (--force runs it again)\n", t.name.c_str(),
                dir.c_str());
    return 0;
  }
  if (!force && st.state == UnitState::foreign)
    throw std::runtime_error(dir + " holds " + st.reason + ": choose another --out, or add --force to replace it");
  // SIGINT or SIGTERM (a SLURM job's end: scancel, or its time limit) stops
  // the test at its next step with a checkpoint, which the same `run --test`
  // goes on from.
  install_stop_handlers();
  const TestResult r = run_planned_test(t, dir, threads, checkpoint_every, {}, record);
  if (!r.paused_at.empty()) {
    std::printf("%s: stopped at step %lld; to go on, run the same command again, or:\n  breccia resume %s\n"
                "state_hash=%s\n",
                r.name.c_str(), static_cast<long long>(r.steps), r.paused_at.c_str(), r.state_hash.c_str());
    return stop_exit_code();
  }
  if (!r.error.empty()) {
    std::fprintf(stderr, "breccia: test %s failed: %s\n", r.name.c_str(), r.error.c_str());
    return 1;
  }
  if (!r.warning.empty()) std::fprintf(stderr, "breccia: warning: %s\n", r.warning.c_str());
  if (r.oedometer) {
    print_oedometer_result(r);
    std::printf("results: %s\nstate_hash=%s\n", dir.c_str(), r.state_hash.c_str());
    return 0;
  }
  if (r.crush) {
    print_crush_result(r);
    std::printf("results: %s\nstate_hash=%s\n", dir.c_str(), r.state_hash.c_str());
    return 0;
  }
  std::printf("%s: %s, bonds broken %.2f %%, %lld steps, %.1f s, state_hash=%s\n", r.name.c_str(),
              peak_text(r).c_str(), r.bonds_broken_pct,
              static_cast<long long>(r.steps), r.wall_seconds, r.state_hash.c_str());
  std::printf("results: %s\nstate_hash=%s\n", dir.c_str(), r.state_hash.c_str());
  return 0;
}

}  // namespace breccia::cli
