// `breccia merge DIR`: the campaign's tables from the complete tests of a plan
// folder (lib/app/plan.hpp): table3.csv and table3.md (the figures read the
// test folders and these), and manifest.json, the hashes of every test and of
// its files. The missing tests are named; tests run from another scenario or
// by another build are refused and nothing is written.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "app/campaign.hpp"
#include "app/plan.hpp"

namespace breccia {

struct MergeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MergeReport {
  Plan plan;
  std::vector<TestResult> results;  ///< the complete tests, in plan order
  std::vector<std::pair<std::string, std::string>> missing;  ///< name, why
};

/// Reads a test's summary.json back into a TestResult (the fields Table 3 and
/// the CLI print); throws std::runtime_error naming the file.
TestResult read_summary(const std::string& path);

/// Merges DIR: writes DIR/table3.csv, DIR/table3.md and DIR/manifest.json
/// from the complete tests. Throws MergeError, writing nothing, when a test's
/// folder holds a run of another scenario or build, or when DIR has no plan.
MergeReport merge_campaign(const std::string& dir);

/// The folder of planned test `t` under the campaign folder `dir` (the name
/// rule applied) when it holds a complete run of it; otherwise "" with the
/// test recorded as missing in `rep`, or, a run of another scenario or build,
/// appended to `foreign` ("\n  NAME: reason"). Every test kind's merge uses it.
std::string complete_unit_dir(const std::string& dir, const PlannedTest& t, MergeReport& rep, std::string& foreign);

}  // namespace breccia
