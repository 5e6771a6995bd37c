#include "app/test_unit.hpp"

#include <cstdio>
#include <filesystem>

#include "app/json_file.hpp"
#include "format/file_io.hpp"
#include "format/safe_write.hpp"
#include "app/crush_run.hpp"
#include "app/oedometer_run.hpp"
#include "app/test_lock.hpp"
#include "app/test_tracker.hpp"

namespace fs = std::filesystem;

namespace breccia {

TestResult run_planned_test(const PlannedTest& t, const std::string& dir, int threads, std::int64_t checkpoint_every,
                            const std::function<void(Stage, double)>& on_progress, const std::string& record_path,
                            std::int64_t record_checkpoint_every, const TestControl& control) {
  fs::create_directories(dir);
  // Before anything in the folder is read or changed: a second run of the
  // test while one runs is refused (AlreadyRunning) and touches nothing.
  const TestFolderLock lock(dir);
  const std::string spec = test_spec_json(t);
  // A run of this same spec that stopped (killed, or stopped by a signal)
  // and left a checkpoint with its tracker goes on from there: the bits are
  // those of an uninterrupted run (run_test's resume). Not when it finished
  // (a summary), not with a record (a record starts at step 0).
  TestControl ctl = control;
  const std::string ck = dir + "/checkpoint.brc";
  std::error_code ec;
  if (ctl.resume_from.empty() && record_path.empty() && !fs::exists(dir + "/summary.json", ec) &&
      fs::exists(ck, ec) && fs::exists(tracker_path(ck), ec) && fs::exists(dir + "/spec.json", ec)) {
    try {
      const auto old = read_file(dir + "/spec.json", kMaxJsonBytes, "test spec");
      if (std::string(old.begin(), old.end()) == spec) ctl.resume_from = ck;
    } catch (const std::exception&) {
      // (an unreadable spec.json: run afresh)
    }
  }
  // A summary or error left by an earlier run must not stand beside this
  // run's partial files.
  fs::remove(dir + "/summary.json");
  fs::remove(dir + "/error.txt");
  write_file_atomic(dir + "/spec.json", {reinterpret_cast<const std::uint8_t*>(spec.data()), spec.size()});
  TestResult r;
  auto run = [&](const TestControl& c) {
    if (t.is_oedometer)
      return run_oedometer_test(t.oedometer, dir, threads,
                                checkpoint_every >= 0 ? checkpoint_every : t.checkpoint_every, on_progress,
                                record_path, record_checkpoint_every, c);
    if (t.is_crush)
      return run_crush_test(t.crush, dir, threads, checkpoint_every >= 0 ? checkpoint_every : t.checkpoint_every,
                            on_progress, record_path, record_checkpoint_every, c);
    return run_test(t.spec, t.shear, dir, threads, checkpoint_every >= 0 ? checkpoint_every : t.checkpoint_every,
                    on_progress, record_path, record_checkpoint_every, c);
  };
  try {
    if (!ctl.resume_from.empty()) {
      std::printf("%s: going on from %s\n", t.name.c_str(), ck.c_str());
      std::fflush(stdout);
      try {
        r = run(ctl);
      } catch (const std::exception& e) {
        // A checkpoint that cannot be resumed: from step 0 instead.
        std::fprintf(stderr, "breccia: %s: cannot go on from %s (%s): running it from the start\n",
                     t.name.c_str(), ck.c_str(), e.what());
        ctl.resume_from.clear();
        r = run(ctl);
      }
    } else {
      r = run(ctl);
    }
    if (r.seed_index != t.seed_index && r.paused_at.empty()) {
      // run_test knows the spec, not which sample of the campaign it is.
      r.seed_index = t.seed_index;
      write_summary(r, dir + "/summary.json");
    }
  } catch (const std::exception& e) {
    r.error = e.what();
    fs::remove(dir + "/summary.json");
    try {
      write_text_atomic(dir + "/error.txt", r.error + "\n");
    } catch (const std::exception&) {
      // (the error is also in the returned result; a full disk must not hide it)
    }
  }
  r.dir = dir;
  r.name = t.name;
  r.series = t.series;
  r.sigma3_mpa = t.sigma3_mpa;
  r.seed_index = t.seed_index;
  r.seed = t.seed;
  return r;
}

UnitStatus unit_status(const PlannedTest& t, const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return {UnitState::missing, "not run (no folder " + dir + ")"};
  if (fs::exists(dir + "/error.txt", ec)) {
    std::string why;
    try {
      why = read_text_file(dir + "/error.txt", kMaxJsonBytes, "error file");
      why = why.substr(0, why.find('\n'));
    } catch (const FileError& e) {
      why = e.what();
    }
    return {UnitState::missing, "failed: " + why};
  }
  if (!fs::exists(dir + "/summary.json", ec))
    return {UnitState::missing, "incomplete: no summary.json (stopped, killed or still running)"};
  // The spec it ran: of this scenario and this build?
  if (fs::exists(dir + "/spec.json", ec)) {
    PlannedTest ran;
    try {
      ran = read_test_spec(dir + "/spec.json");
    } catch (const std::exception& e) {
      return {UnitState::foreign, e.what()};
    }
    if (ran.scenario_hash != t.scenario_hash)
      return {UnitState::foreign, "a run of another scenario (scenario hash " + ran.scenario_hash + ", the plan's " +
                                      t.scenario_hash + ")"};
    if (ran.name != t.name) return {UnitState::foreign, "a run of test " + ran.name};
  } else {
    return {UnitState::foreign, "no spec.json: not run from a plan of this build"};
  }
  // Which build ran it: a summary without those fields, each a string, is
  // unreadable (missing: run it again), not another build's.
  std::string layout, version, name;
  try {
    const OrderedJson j = read_json_file(dir + "/summary.json", "summary");
    const JsonFields f(j, dir + "/summary.json");
    layout = f.string("layout_hash");
    version = f.string("breccia_version");
    name = f.string("name");
  } catch (const std::exception& e) {
    return {UnitState::missing, std::string("incomplete: unreadable summary: ") + e.what()};
  }
  if (layout != t.layout_hash)
    return {UnitState::foreign, "run by a build with another state layout (layout hash " + layout + ", the plan's " +
                                    t.layout_hash + ")"};
  if (version != t.version)
    return {UnitState::foreign, "run by breccia " + version + ", the plan is of breccia " + t.version};
  if (name != t.name) return {UnitState::foreign, "summary.json is of test " + name};
  return {UnitState::complete, {}};
}

}  // namespace breccia
