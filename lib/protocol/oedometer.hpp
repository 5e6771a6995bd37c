// Oedometer compression (docs/model.md section 10): the biaxial test's
// assembly compacted in its box of four rigid walls to the first stress,
// then the lateral walls and the bottom fixed and the top platen, the stress
// servo of the walls, loaded in stages up a rising list of stresses and
// unloaded down it, each stage held until the sample is balanced. Each
// stage's end is recorded (void ratio, stresses, K0, breakage, grading) in
// OedometerState, so that a driver can checkpoint and resume anywhere and
// write every table from the state alone.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "protocol/spec.hpp"
#include "step/world.hpp"

namespace breccia {

/// What every oedometer test of a campaign shares (a scenario's [oedometer] keys).
struct OedometerSettings {
  /// The loading stages' vertical stresses, Pa, strictly rising; the first is
  /// the compaction's (all four walls servoed to it, the [compaction] keys).
  std::vector<double> stresses;
  /// Unloading ends at this stress, Pa (0: the first stage's). The unloading
  /// stages are the loading list's stresses above it, downwards, then it.
  double unload_to = 0.0;
  double tolerance = 0.01;          ///< |sigma_platen - target| / target to accept a stage
  double balance = 0.01;            ///< unbalanced_ratio to accept a stage (measure/balance.hpp)
  std::int64_t min_stage_steps = 1000;    ///< steps before a stage may end
  std::int64_t max_stage_steps = 100000;  ///< a stage's cap: it ends there unbalanced (reported)
  int sieves = 24;                  ///< grading sieves, log-spaced from the cut-off to the largest grain
};

/// The stresses of a logarithmic list: start, start 2^(1/n), ... up to end
/// (end included when it falls on the list within 1e-9), Pa.
std::vector<double> log_stage_stresses(double start, double end, int per_doubling);

/// One stage's end (or the compaction's, stage 0).
struct OedometerRecord {
  int stage = 0;                 ///< 0: the compaction; then the loading and unloading stages in order
  bool unloading = false;
  double target = 0.0;           ///< Pa
  double sigma_v = 0.0;          ///< the top platen's stress, Pa (compression +)
  double sigma_v_bottom = 0.0;   ///< the bottom wall's, Pa
  double sigma_h = 0.0;          ///< the mean of the two lateral walls', Pa
  double k0 = 0.0;               ///< sigma_h / sigma_v
  double width = 0.0, height = 0.0;  ///< the box's inside, m
  double void_ratio = 0.0, porosity = 0.0;
  std::int32_t bonds_broken = 0, fragments = 0;
  double hardin_br = 0.0, einav_br = 0.0;  ///< Hardin's B_r, Einav's B_r* (measure/grading.hpp)
  double fractal_dimension = 0.0;  ///< D of N(>= d) ~ d^-D over the fragments (measure/fractal.hpp)
  double unbalanced = 0.0;       ///< unbalanced_ratio at the stage's end
  std::int64_t steps = 0;        ///< the stage's steps
  std::int64_t step = 0;         ///< the world's step at its end
  bool balanced = false;         ///< false: the stage hit its cap (max_stage_steps, or compaction.max_steps)
  std::vector<double> passing;   ///< percent passing at each sieve
};

struct OedometerState {
  int stage = 0;                 ///< index into oedometer_targets; == its size: done
  std::int64_t stage_steps = 0;
  double solid_area = 0.0;       ///< the cells' area, m^2 (constant: cells do not break)
  double d_cut = 0.0;            ///< the grading's cut-off: the smallest cell's equivalent diameter, m
  std::vector<double> sieves;    ///< m, from d_cut to the largest grain's diameter x 1.05
  std::vector<double> initial_passing;  ///< the generated assembly's grading
  std::vector<OedometerRecord> records;
};

struct OedometerSpec {
  BiaxialSpec base;              ///< the series: material, bonds, generation, [boundary], [compaction], run options
  OedometerSettings settings;
  int seed_index = 0;            ///< which sample of the campaign (generation.seed holds its seed), 0-based
};

/// Every stage's target stress, Pa: the loading list, then the unloading stages.
std::vector<double> oedometer_targets(const OedometerSettings& s);

/// Throws std::invalid_argument naming the key for what cannot run: a list
/// that does not rise, a stress <= 0, a tolerance out of range, gravity, a
/// flexible boundary...
void validate_oedometer_spec(const OedometerSpec& s);

class OedometerTest {
 public:
  explicit OedometerTest(const OedometerSpec& spec);
  /// Resumed from a checkpoint's world and state.
  OedometerTest(const OedometerSpec& spec, World world, const OedometerState& state);

  const OedometerSpec& spec() const { return spec_; }
  World& world() { return world_; }
  const World& world() const { return world_; }
  const OedometerState& state() const { return state_; }
  bool done() const { return state_.stage >= static_cast<int>(targets_.size()); }
  const std::vector<double>& targets() const { return targets_; }
  /// The current stage's target, Pa (the last one's once done).
  double target() const { return targets_[std::min<std::size_t>(state_.stage, targets_.size() - 1)]; }

  /// One step; ends the stage (recording it) when it is balanced or capped.
  void step();
  /// The state of the sample now, as a stage's end would record it.
  OedometerRecord measure() const;
  /// Fraction of the stages done, 0..1.
  double progress() const;
  const std::string& warning() const { return warning_; }

 private:
  void begin_stage();
  bool balanced() const;  // the stage's criterion: unbalanced force and platen stress

  OedometerSpec spec_;
  World world_;
  OedometerState state_;
  std::vector<double> targets_;
  std::string warning_;
};

}  // namespace breccia
