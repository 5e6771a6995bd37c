// Table 3 of the paper from a campaign's results: per test and sample
// (table3.csv), mean +- sd over the samples beside the paper (table3.md), and
// the three-column comparison literal / calibrated / paper.
#pragma once
#include <string>
#include <vector>

#include "app/campaign.hpp"

namespace breccia {

/// Mean and sample standard deviation of phi_peak over the seeds of one test.
struct SeedStats {
  char series = 'A';
  double sigma3_mpa = 0.0;
  int n = 0;
  double phi_mean = 0.0, phi_sd = 0.0, strain_mean = 0.0, broken_mean = 0.0, broken_sd = 0.0;
  /// Samples whose peak was not reached (TestResult::peak_reached false):
  /// their phi, and so the mean, is a lower bound.
  int still_rising = 0;
};
std::vector<SeedStats> seed_stats(const std::vector<TestResult>& results);

/// table3.csv (one row per test and seed) and table3.md (mean +- sd over the
/// seeds beside the paper). `note` is printed under the title.
void write_table3(const std::vector<TestResult>& results, const std::string& out_dir, bool quick = false,
                  const std::string& note = {});

/// One row of a table3.csv read back.
struct Table3Row {
  std::string series;
  double sigma3_mpa = 0.0, phi_peak_deg = 0.0, axial_strain_at_peak = 0.0, bonds_broken_pct = 0.0;
  double volumetric_strain_final = 0.0;
  /// 1 reached, 0 still rising at the end (phi a lower bound), -1 unknown (no
  /// such column or cell: a table of an earlier build).
  int peak_reached = -1;
  std::string state_hash;
};
/// Reads DIR/table3.csv; throws std::runtime_error naming the file and line.
std::vector<Table3Row> read_table3(const std::string& dir);

/// table3_comparison.md and .csv in `out_dir`: per series and sigma3 the
/// literal campaign, the calibrated one (mean +- sd over its samples) and the
/// paper, with which numbers were fitted and which predicted.
/// Several calibrated folders (the same campaign, other samples) are pooled.
void write_table3_comparison(const std::string& literal_dir, const std::vector<std::string>& calibrated_dirs,
                             const std::string& out_dir);

}  // namespace breccia
