// One planned test as a unit of work: run into its own folder, and whether a
// folder holds a complete run of it. A folder is complete only when its
// summary.json exists: run_test writes it last, atomically, after curves.csv,
// breaks.csv, final.brc and peak.brc.
#pragma once
#include <functional>
#include <string>

#include "app/campaign.hpp"
#include "app/plan.hpp"

namespace breccia {

/// Runs `t` into `dir`: takes the folder's lock (app/test_lock.hpp; throws
/// AlreadyRunning, having changed nothing, while another process runs a test
/// there), removes a stale summary.json and error.txt, writes
/// spec.json (the test's spec file) first, runs it (run_test) and returns its
/// result. A stopped or killed run of the same spec that left checkpoint.brc
/// and its tracker goes on from there (the same bits), unless it had finished
/// or a record is asked for. A test that throws leaves error.txt with the reason and no
/// summary.json; the exception's message is in the result's `error`.
/// `checkpoint_every` < 0: the planned interval.
TestResult run_planned_test(const PlannedTest& t, const std::string& dir, int threads, std::int64_t checkpoint_every,
                            const std::function<void(Stage, double)>& on_progress = {},
                            const std::string& record_path = {},
                            std::int64_t record_checkpoint_every = kRecordCheckpointEvery,
                            const TestControl& control = {});

enum class UnitState {
  complete,  ///< summary.json of this test, by a build of this layout and version
  missing,   ///< not run, still running, stopped, killed or failed (`reason` says which)
  foreign,   ///< a run of another scenario or build: a merge must not mix it in
};
struct UnitStatus {
  UnitState state = UnitState::missing;
  std::string reason;  ///< for missing and foreign, in words
};

/// What `dir` holds of the planned test `t`.
UnitStatus unit_status(const PlannedTest& t, const std::string& dir);

}  // namespace breccia
