// The biaxial test as stages (docs/model.md section 5): compaction to sigma3,
// then shearing at a constant axial strain rate with the lateral stress held.
// Each stage advances step by step, so a driver can sample, checkpoint and
// resume anywhere; the controller state is part of BiaxialState.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "boundary/flexible.hpp"
#include "measure/sample.hpp"
#include "protocol/spec.hpp"
#include "step/world.hpp"

namespace breccia {

enum class Stage : std::uint8_t { compaction = 0, shear = 1, done = 2 };
const char* stage_name(Stage s);

struct BiaxialState {
  Stage stage = Stage::compaction;
  std::int64_t stage_steps = 0;
  // Reference geometry at the start of shearing.
  double h0 = 0.0, w0 = 0.0, a0 = 0.0;  ///< m, m, m^2
  double t0 = 0.0;                      ///< s
  // Flexible boundary (lateral stress; platens load axially in shear): a copy
  // of the world's (World::boundary.flex, which the recorded step updates),
  // kept in step by BiaxialTest for the protocol blob.
  FlexibleBoundary flex;
  /// The compaction criterion's last value (checked every 100 steps after
  /// min_steps; measure/balance.hpp). Rows of curves.csv measure it afresh.
  double unbalanced = 1.0;
  bool compaction_converged = false;    ///< false if compaction stopped at max_steps
};

class BiaxialTest {
 public:
  explicit BiaxialTest(const BiaxialSpec& spec);
  BiaxialTest(const BiaxialSpec& spec, World world, const BiaxialState& state);

  const BiaxialSpec& spec() const { return spec_; }
  World& world() { return world_; }
  const World& world() const { return world_; }
  const BiaxialState& state() const { return state_; }

  /// One step of the current stage with its boundary control; moves to the
  /// next stage when the current one is complete.
  void step();
  /// Steps until the stage changes or `max_steps` have run; returns steps run.
  std::int64_t run_stage(std::int64_t max_steps);

  SampleGeometry geometry() const;
  Sample sample() const { return measure_sample(world_, geometry()); }
  /// Axial strain, compression +.
  double axial_strain() const;
  /// Non-empty when the time step is above the safe fraction of the critical one.
  const std::string& warning() const { return warning_; }
  /// Fraction of the current stage done, 0..1 (compaction: by its step cap).
  double progress() const;

 private:
  void begin_compaction();
  void begin_shear();
  void place_platens();  // flexible: two frictionless platens on the sample's top and bottom
  bool compaction_done();
  void schedule_boundary();
  std::vector<Wall*> platens();
  double platen_gap() const;

  BiaxialSpec spec_;
  World world_;
  BiaxialState state_;
  std::string warning_;
};

}  // namespace breccia
