// Runs a campaign of biaxial tests (independent tests in parallel threads) and
// writes its files: per test curves.csv, breaks.csv, summary.json, final.brc;
// for the campaign table3.csv and table3.md beside the paper's values.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "app/scenario.hpp"
#include "protocol/biaxial.hpp"

namespace breccia {

struct CampaignOptions {
  std::string out_dir = "results/paper";
  int jobs = 0;            ///< tests at once (0: the number of cores)
  int threads = 0;         ///< OpenMP threads inside each test (0: each spec's step.threads)
  bool progress = false;   ///< a live status line on stderr (a terminal)
  bool plain_progress = false;  ///< a plain progress line on stderr every progress_every seconds
  double progress_every = 30.0; ///< seconds between plain lines, on stderr and in OUT/breccia.log
  std::string record_path; ///< run record FILE (one per test, the test name added; "" for none)
  std::int64_t checkpoint_every = 0;
  std::int64_t dump_every = 0;  ///< TestControl::dump_every of every test
};

struct TestResult {
  char series = 'A';           ///< 'A', 'B' or 'I' (B-inf): series_name()
  double sigma3_mpa = 0.0;
  int seed_index = 0;          ///< 0-based sample index (generation.seed + it)
  std::uint64_t seed = 0;      ///< the generation seed used
  std::string name;            ///< e.g. "B_1MPa" or "B_1MPa_s2"
  // The calibration as applied (docs/model.md section 8).
  double stiffness_scale = 1.0, strength_scale = 1.0;
  double dt = 0.0, damp_t = 0.0, damp_r = 0.0;
  double dt_critical_fraction = 0.0;  ///< > 0: dt was derived from the assembly (docs/model.md section 4)
  WeibullStrength weibull;            ///< the bond strength law, when on
  /// Mass-proportional damping resists the affine shearing flow: the platen
  /// stress it adds is about rho c_t rate H^2 / 8 (H the sample height); this
  /// is that estimate over sigma3.
  double damping_stress_ratio = 0.0;
  /// |lateral stress - sigma3| / sigma3 over shearing (the servo): largest
  /// (spikes at slip events), mean over the samples, and at the peak.
  double lateral_error_max = 0.0, lateral_error_mean = 0.0, lateral_error_at_peak = 0.0;
  /// Bonds broken by a third of the final strain, % of all bonds.
  double bonds_broken_pct_third = 0.0;
  int breaks_tension = 0, breaks_compression = 0, breaks_shear = 0;
  /// From the rows of shearing, the end row included; NaN (null) when the
  /// test has none (a compaction-only run) or no compression peak.
  double phi_peak_deg = 0.0, axial_strain_at_peak = 0.0, phi_residual_deg = 0.0;
  /// False when the largest sin_phi_boundary is the end row's: still rising
  /// when shearing stopped, so phi_peak_deg is a lower bound of the peak.
  /// Empty when there is no peak (no shearing).
  std::optional<bool> peak_reached;
  double bonds_broken_pct = 0.0, particles_broken_pct = 0.0;
  double volumetric_strain_final = 0.0, max_dilation = 0.0;
  double z_initial = 0.0, z_final = 0.0;
  double marsal_bg = 0.0, hardin_br = 0.0;
  double max_overlap_rel = 0.0;
  std::int64_t steps = 0, compaction_steps = 0;
  bool compaction_converged = false;
  int bodies = 0, bonds = 0, breaks = 0;
  double wall_seconds = 0.0;
  std::string state_hash;
  std::string dir;
  std::string error;  ///< non-empty if the test failed
  /// Non-empty when the test stopped before its end (a signal, or
  /// TestControl::stop_at_step): the checkpoint to resume it from.
  std::string paused_at;
  std::string warning;  ///< e.g. a time step above the safe fraction
  /// A single-grain crush (app/crush_run.hpp) rather than a biaxial test:
  /// which grain, its diameter (m), peak force (N/m per metre of thickness),
  /// characteristic stress F / d (Pa) and fragments at the end.
  bool crush = false;
  int size_index = 0;
  double diameter = 0.0, peak_force = 0.0, crush_sigma = 0.0;
  int fragments = 0;
  /// An oedometer test (app/oedometer_run.hpp): its yield stress (Pa, 0:
  /// none found), compression and swelling indices, the void ratio after
  /// compaction and at the largest stress, and the stages that hit their cap.
  bool oedometer = false;
  double yield_stress = 0.0, compression_index = 0.0, swelling_index = 0.0;
  double e_initial = 0.0, e_at_max = 0.0;
  int stages = 0, stages_capped = 0;
};

/// A run warns when a row's max_overlap_rel (contact depth over the smaller
/// body's size) exceeds this: the contacts are too soft for the stress, and
/// grains visibly sink into each other and into the walls.
inline constexpr double kOverlapWarnRel = 0.1;

/// The paper's friction angle (Table 3), deg, or NaN when it has none (B-inf
/// has none: it is our control).
double paper_phi_deg(char series, double sigma3_mpa);



/// Runs one test to the end, writing into `dir`. `on_progress(stage, fraction)`
/// is called now and then (from the test's thread).
inline constexpr std::int64_t kRecordHashEvery = 100;
inline constexpr std::int64_t kRecordCheckpointEvery = 10000;

/// Resuming and pausing a test. A paused test leaves DIR/checkpoint.brc with
/// DIR/checkpoint.json (what was tracked so far, app/test_tracker.hpp), its
/// curves.csv and breaks.csv so far, and no summary.json.
struct TestControl {
  std::string resume_from;         ///< a checkpoint of this test in its DIR ("" for a fresh test)
  std::int64_t stop_at_step = -1;  ///< pause at this step (-1: run to the end)
  /// VTK of the state every N steps and at the end into DIR/vtk/ (0: none).
  std::int64_t dump_every = 0;
};

/// With `record_path`, also writes a run record of the test (a state hash
/// every kRecordHashEvery steps, a checkpoint every kRecordCheckpointEvery).
/// threads > 0 overrides the spec's step.threads (an explicit CLI flag); 0 keeps it.
TestResult run_test(const BiaxialSpec& spec, bool shear, const std::string& dir, int threads,
                    std::int64_t checkpoint_every, const std::function<void(Stage, double)>& on_progress,
                    const std::string& record_path = {},
                    std::int64_t record_checkpoint_every = kRecordCheckpointEvery,
                    const TestControl& control = {});



/// ", still rising at the end of shearing: a lower bound" when the test's
/// peak was not reached, else "": for the lines that print phi_peak.
const char* peak_remark(const TestResult& r);
/// "phi_peak=P deg at strain E" with peak_remark, or "no friction angle
/// (...)" for a test without a peak (a compaction-only run).
std::string peak_text(const TestResult& r);

/// A test paused at `checkpoint` (saved, its record and curves closed): its
/// breaks.csv written beside it in `dir`, and `r` says where it stopped and
/// in which state. The same for every test kind.
void note_paused(TestResult& r, const World& w, const std::string& dir, const std::string& checkpoint,
                 double wall_seconds);

/// Writes a test's summary.json (atomically: it marks the folder complete).
void write_summary(const TestResult& r, const std::string& path);

/// When every test of the campaign planned in `out_dir` (its plan.json) is
/// complete, merges it (merge_campaign: table3.csv, table3.md, manifest.json)
/// and returns true; else false and writes nothing (e.g. after a test stopped
/// by a signal was resumed, once the last one ends).
bool complete_table3(const std::string& out_dir);

/// Runs every test of the scenario; returns the results in (series, sigma3) order.
std::vector<TestResult> run_campaign(const Scenario& sc, const CampaignOptions& opt);



}  // namespace breccia
