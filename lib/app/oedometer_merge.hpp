// The tables of an oedometer campaign (docs/outputs.md, "An oedometer
// campaign"), from the complete tests of its plan folder: oedometer.csv (one
// row per test: the yield stress, C_c and C_s with their ranges and R^2, the
// breakage at the largest stress), oedometer_stages.csv (every test's
// stages), oedometer.md (all of it to read) and manifest.json (hashes), the
// way `breccia merge` writes Table 3 for a biaxial campaign.
#pragma once
#include <string>
#include <vector>

#include "app/merge.hpp"

namespace breccia {

/// One stage of a test, read back from its summary.json.
struct OedometerStageRow {
  int stage = 0;
  std::string kind;  ///< "compaction", "load", "unload"
  double target = 0.0, sigma_v = 0.0, sigma_h = 0.0, k0 = 0.0, void_ratio = 0.0, porosity = 0.0;
  int bonds_broken = 0, fragments = 0;
  double hardin_br = 0.0, einav_br = 0.0, fractal_dimension = 0.0;
  bool balanced = false;
};

/// One test's results, read back from its summary.json.
struct OedometerRow {
  std::string name, series, state_hash;
  int seed_index = 0, grains = 0, cells = 0, bonds = 0, stages_capped = 0;
  double yield_stress = 0.0;  ///< Pa; NaN: none found
  double cc = 0.0, cc_r2 = 0.0, cc_from = 0.0, cc_to = 0.0;
  int cc_points = 0;
  double cs = 0.0, cs_r2 = 0.0;
  int cs_points = 0;
  double wall_seconds = 0.0;
  std::int64_t steps = 0;
  std::vector<OedometerStageRow> stages;
};

/// Throws std::runtime_error naming the file when it is not an oedometer test's summary.
OedometerRow read_oedometer_summary(const std::string& path);

/// Writes oedometer.csv, oedometer_stages.csv and oedometer.md in `dir`
/// (`note` under the title: an incomplete campaign).
void write_oedometer_tables(const std::vector<OedometerRow>& rows, const std::string& dir, bool quick,
                            const std::string& note);

/// merge_campaign for an oedometer plan: the tables above and manifest.json.
/// Throws MergeError, writing nothing, when a folder holds a run of another
/// scenario or build.
MergeReport merge_oedometer_campaign(const std::string& dir, Plan plan);

}  // namespace breccia
