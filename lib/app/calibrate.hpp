// `breccia calibrate`: fits the two scale parameters of the reproduction
// (docs/model.md section 8), each on one published number, by false position
// (Illinois) on a bracket in log space:
//   1. s_k (material.contact_stiffness_scale) on series A alone: the fall of
//      phi from the lowest to the highest sigma3 (paper: 37.6 - 33.4 = 4.2 deg);
//   2. with s_k frozen, the bond stiffness ratio lambda (series.B.lambda:
//      Kn Lb = lambda kn) on series B at 1 MPa (paper: 27.4 deg).
// Every evaluation is a set of ordinary campaign tests run in parallel; their
// results and hashes go to calibration.json after each one, so a stopped
// calibration resumes where it was (same scenario text: same runs reused).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "app/campaign.hpp"

namespace breccia {

/// Sets `key` in `[table]` of a TOML scenario text (replacing its value, or
/// adding the key, or the table): how a trial value becomes a scenario.
std::string set_scenario_key(const std::string& toml, const std::string& table, const std::string& key,
                             const std::string& value);

struct CalibrationStage {
  std::string parameter;   ///< "contact_stiffness_scale" or "lambda"
  std::string table;       ///< its TOML table: "material" or "series.B"
  std::string response;    ///< what is matched, in words
  double target = 0.0;     ///< deg
  double tolerance = 0.0;  ///< deg: stop when |response - target| <= this
  double lo = 1.0, hi = 64.0;  ///< bracket of the parameter
  bool run = true;
};

struct CalibrationEval {
  std::string parameter;
  double value = 0.0;
  double response = 0.0;   ///< deg
  std::vector<TestResult> tests;
  bool reused = false;     ///< read back from an earlier calibration.json
};

struct CalibrationOutcome {
  std::string parameter;
  double value = 0.0;       ///< the fitted value (or the scenario's, when not bracketed)
  double response = 0.0, target = 0.0, tolerance = 0.0;
  bool converged = false;
  bool bracketed = false;
  bool monotone = false;    ///< the responses of the runs made are monotone in the parameter
  std::string note;         ///< why it stopped
};

struct CalibrationOptions {
  std::string out_dir = "results/calibration";
  int jobs = 0, threads = 0;  // threads 0: each spec's step.threads
  int max_evals = 8;        ///< per stage, bracket ends included
  int seeds = 0;            ///< samples per test (0: the scenario's)
  bool progress = false;
  std::vector<CalibrationStage> stages;  ///< empty: the two stages above with their defaults
  /// Each evaluation is a batch of test specs in OUT/runs/<parameter>_<value>
  /// (a plan folder, docs/cluster.md). plan_only: run no test; a batch whose
  /// tests are all complete is merged, the first one that is not is planned
  /// and the calibration stops (CalibrationReport::pending_dir), to be run by
  /// Snakemake, SLURM or `breccia run --test`, and called again.
  bool plan_only = false;
  /// --continue: a batch whose tests are all complete is merged, not run again.
  bool reuse_complete = false;
  std::function<void(const std::string&)> log;  ///< one line per evaluation
};

struct CalibrationReport {
  std::vector<CalibrationOutcome> outcomes;
  std::vector<CalibrationEval> evals;
  std::string scenario_text;  ///< with the fitted values: calibrated.toml
  std::string pending_dir;    ///< plan_only: the batch planned and waiting ("" when finished)
  std::size_t pending_tests = 0;
};

/// The two stages with the paper's targets and our brackets.
std::vector<CalibrationStage> default_calibration_stages();

/// Runs the calibration of `toml` (a scenario text; `quick` applies
/// quick_scenario to every evaluation). Writes OUT/calibration.json,
/// OUT/calibrated.toml and each evaluation's tests under OUT/runs/.
CalibrationReport calibrate(const std::string& toml, const std::string& origin, bool quick,
                            const CalibrationOptions& opt);

}  // namespace breccia
