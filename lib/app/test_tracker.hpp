// What run_test accumulates over a test's samples (the peak, the residual, the
// servo's error, dilation, the grading before shearing), saved beside each
// checkpoint of the test (checkpoint.json) so that a test resumed from that
// checkpoint ends with the summary of the uninterrupted run.
#pragma once
#include <cstdint>
#include <string>

#include "format/checkpoint.hpp"
#include "measure/grading.hpp"
#include "measure/sample.hpp"

namespace breccia {

struct TestTracker {
  std::int64_t step = 0;  ///< the checkpoint's step
  double best_sin_phi = -1.0, sum_residual = 0.0, max_dilation = 0.0, last_volumetric = 0.0;
  int n_residual = 0;
  bool first_shear = true, first_row_done = false;
  double lateral_sum = 0.0;
  int lateral_n = 0;
  double lateral_error_max = 0.0, lateral_error_at_peak = 0.0, axial_strain_at_peak = 0.0;
  double damping_stress_ratio = 0.0, bonds_broken_pct_third = 0.0, z_initial = 0.0, z_final = 0.0;
  double max_overlap_rel = 0.0;  ///< the largest over every row so far (compaction and shearing)
  std::int64_t compaction_steps = 0;
  bool compaction_converged = false;
  double wall_seconds = 0.0;  ///< spent on the test up to the checkpoint
  GradingCurve before;        ///< grading of the assembly as generated
  std::string warning;        ///< the test's warning when it was set up
};

/// What track_shear_row needs of the test's spec.
struct ShearRowSpec {
  double sigma3 = 0.0;        ///< Pa
  double final_strain = 0.0;  ///< the axial strain shearing stops at
  /// For the damping-stress estimate (TestResult::damping_stress_ratio):
  /// kg/m^3, 1/s, 1/s.
  double density = 0.0, damp_t = 0.0, strain_rate = 0.0;
  /// Mass-proportional damping resists the affine shearing flow: the platen
  /// stress it adds, rho c_t rate H^2 / 8 for a sample of height H, over sigma3.
  double damping_stress_ratio(double height) const {
    return density * damp_t * strain_rate * height * height / 8.0 / sigma3;
  }
};

/// Folds one row of shearing into `t`: every row of the stage and the end
/// row alike, so that the end-of-test values are the end state's and the peak
/// can be the end row. Returns true when the row is a new peak (a compression
/// peak: the axial stress above the lateral one).
bool track_shear_row(TestTracker& t, const Sample& row, const ShearRowSpec& spec);

/// The tracker beside a checkpoint: DIR/NAME.brc -> DIR/NAME.json.
std::string tracker_path(const std::string& checkpoint_path);

/// Writes `path` (JSON; doubles round-trip exactly) via a temporary file.
void save_tracker(const std::string& path, const TestTracker& t);
/// Throws FileError (format/file_io.hpp) naming the file when it is missing or malformed.
TestTracker load_tracker(const std::string& path);

/// What a test of any kind resumes from: a checkpoint and the tracker written
/// beside it, checked to be of the same step (else std::runtime_error naming
/// both); `threads` > 0 replaces the saved thread count (a run option).
struct ResumePoint {
  LoadedCheckpoint checkpoint;
  TestTracker tracker;
};
ResumePoint load_resume_point(const std::string& checkpoint_path, int threads);

}  // namespace breccia
