// The tables of a crush campaign (docs/outputs.md, "A crush campaign"), from
// the complete grains of its plan folder: crush.csv (one row per grain, with
// its survival probability), crush_sizes.csv (per size the Weibull fit),
// crush_fit.json (the same with the size effect), crush.md (all of it to
// read) and manifest.json (hashes), the way `breccia merge` writes Table 3
// for a biaxial campaign.
#pragma once
#include <string>
#include <vector>

#include "app/merge.hpp"
#include "measure/weibull.hpp"

namespace breccia {

/// One grain's results, read back from its summary.json.
struct CrushRow {
  std::string name, end, state_hash;
  int size_index = 0, grain_index = 0, cells = 0, bonds = 0, fragments = 0;
  int tension = 0, compression = 0, shear = 0, before_peak = 0;
  double diameter = 0.0, peak_force = 0.0, sigma = 0.0, strain_at_peak = 0.0, first_break_force = 0.0;
  double largest_fraction = 0.0, wall_seconds = 0.0;
  std::int64_t steps = 0;
  double survival = 0.0;  ///< P_s of its sigma among the grains of its size
  double law_exponent = -1.0;  ///< k of the bonds' strength law (< 0: no law)
};

/// Throws std::runtime_error naming the file when it is not a crush's summary.
CrushRow read_crush_summary(const std::string& path);

struct CrushSize {
  int size_index = 0;
  double diameter = 0.0;
  int grains = 0, splits = 0;  ///< grains, and those that split (not stopped at the largest displacement)
  double sigma_mean = 0.0, sigma_sd = 0.0, fragments_mean = 0.0;
  double tension_pct = 0.0, compression_pct = 0.0, shear_pct = 0.0;  ///< of the bonds broken
  WeibullFit fit;
};

struct CrushSummary {
  std::vector<CrushRow> rows;    ///< by size, then sigma (P_s set)
  std::vector<CrushSize> sizes;  ///< sizes with at least one grain
  LineFit size_effect;           ///< ln sigma_0 against ln d over the fitted sizes
  double m_mean = 0.0;           ///< mean m over the fitted sizes
  double law_exponent = -1.0;    ///< k of the grains' bond strength law (< 0: none, or not one k for all)
};

/// Ranks, fits and the size effect from the grains' rows.
CrushSummary summarise_crush(std::vector<CrushRow> rows);

/// Writes crush.csv, crush_sizes.csv, crush_fit.json and crush.md in `dir`
/// (`note` under the title: an incomplete campaign).
void write_crush_tables(const CrushSummary& s, const std::string& dir, bool quick, const std::string& note);

/// merge_campaign for a crush plan: the tables above and manifest.json.
/// Throws MergeError, writing nothing, when a folder holds a run of another
/// scenario or build.
MergeReport merge_crush_campaign(const std::string& dir, Plan plan);

}  // namespace breccia
