// Single-grain crushing (docs/model.md section 9): one bonded grain squeezed
// between two rigid frictional platens that close at a constant, quasi-static
// speed, until its force has dropped by a set fraction after its peak (the
// major split) or the platens have closed by a set fraction of its diameter.
// Like the biaxial test it advances step by step, so a driver can sample,
// checkpoint and resume anywhere; everything that decides its end is in
// CrushState.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "geom/vec2.hpp"
#include "protocol/spec.hpp"
#include "step/world.hpp"

namespace breccia {

/// What every crush of a campaign shares (a scenario's [crush] keys).
struct CrushSettings {
  double platen_speed = 0.0;      ///< m/s per platen; 0: the quasi-static rule (crush_speed)
  double speed_fraction = 0.01;   ///< beta of the rule: the impact stress rho c_b v over sigma_t
  double platen_friction = 0.5;   ///< platen / grain friction coefficient
  double force_drop = 0.3;        ///< ends once F < (1 - force_drop) F_peak with a bond broken
  /// Ends once the largest fragment holds less than this fraction of the
  /// grain's area: the major split, also when the pieces stay jammed
  /// between the platens and the force does not drop.
  double split_fraction = 0.75;
  double max_displacement = 0.3;  ///< ends once the platens have closed by this fraction of d
  double dt_fraction = 0.25;      ///< dt = this fraction of the grain's critical step
  std::int64_t sample_every = 0;  ///< steps between curve rows (0: a closure of d / 5000 between rows)
  /// false: the grain rests on its longest edge on the bottom platen, as a
  /// grain laid on a platen does; true: a random orientation.
  bool random_orientation = false;
};

/// One crush. `base` is the series the grain is made of: its material, bond
/// law and strengths, cells per grain (breakage.k_min..k_max, split), polygon
/// vertices and seed (generation), damping and run options; its dt is
/// replaced by dt_fraction of the grain's critical step, and its biaxial keys
/// (compaction, shear, boundary, generation.count and diameters) are unused.
struct CrushSpec {
  BiaxialSpec base;
  CrushSettings settings;
  double diameter = 0.2;     ///< the grain's equivalent diameter d, m
  int size_index = 0;        ///< which size of the campaign, 0-based
  int grain_index = 0;       ///< which grain of that size, 0-based
};

enum class CrushStage : std::uint8_t { loading = 0, done = 1 };
enum class CrushEnd : std::uint8_t { none = 0, force_drop = 1, max_displacement = 2, split = 3 };
const char* crush_end_name(CrushEnd e);

struct CrushState {
  CrushStage stage = CrushStage::loading;
  CrushEnd end = CrushEnd::none;
  std::int64_t steps = 0;        ///< steps of loading so far
  double gap0 = 0.0;             ///< platen gap at the start, m
  double speed = 0.0;            ///< each platen's speed, m/s
  double peak_force = 0.0;       ///< largest platen force so far, N/m
  double peak_displacement = 0.0;  ///< platen closure at that peak, m
  std::int64_t peak_step = 0;
  std::int64_t first_break_step = -1;  ///< -1: no bond broken yet
  double first_break_force = 0.0, first_break_displacement = 0.0;  ///< N/m, m
  double largest_fragment = 1.0;  ///< area fraction of the grain's largest fragment
};

/// The quasi-static platen speed, m/s per platen (docs/model.md section 9):
/// v = beta sigma_t / sqrt(rho E_b), E_b = lambda width kn the bond network's
/// modulus, so that the stress of the impact wave rho c_b v is beta of the
/// tensile strength and the loading to failure spans about 1 / (2 beta) of
/// the grain's wave transit times d / c_b.
double crush_speed(const CrushSpec& s);

/// The grain's generation seed: a pure function of (generation.seed, size
/// index, grain index), so any grain of a campaign can be made on its own.
std::uint64_t crush_seed(std::uint64_t seed, int size_index, int grain_index);

/// The grain's cells, centred on the origin: a random angular polygon of
/// equivalent diameter d (the biaxial test's generator), turned to rest on
/// its longest edge (or at random), split into breakage.k_min..k_max cells,
/// all from crush_seed's stream.
std::vector<std::vector<Vec2>> crush_grain_cells(const CrushSpec& s);

/// Throws std::invalid_argument naming the key for a spec that cannot crush:
/// breakage off, bonds that never break, fewer than two cells, a value out of range.
void validate_crush_spec(const CrushSpec& s);

class CrushTest {
 public:
  /// A generated grain (crush_grain_cells).
  explicit CrushTest(const CrushSpec& spec);
  /// Given cells (world frame, tiling a convex grain): the tests' hand-made grains.
  CrushTest(const CrushSpec& spec, const std::vector<std::vector<Vec2>>& cells);
  /// Resumed from a checkpoint's world and state.
  CrushTest(const CrushSpec& spec, World world, const CrushState& state);

  const CrushSpec& spec() const { return spec_; }
  World& world() { return world_; }
  const World& world() const { return world_; }
  const CrushState& state() const { return state_; }
  bool done() const { return state_.stage == CrushStage::done; }

  /// One step; records the peak and the first break; ends the test when due.
  void step();

  /// The mean of the two platens' normal forces, N/m (per metre of thickness).
  double force() const;
  /// sigma = F / d, Pa (force per unit thickness over the diameter).
  double stress() const { return force() / spec_.diameter; }
  /// How far the platens have closed since the start, m.
  double displacement() const;
  /// Fraction of the largest displacement reached, 0..1.
  double progress() const;
  /// Non-empty when dt is above the safe fraction of the critical step.
  const std::string& warning() const { return warning_; }

 private:
  void build(const std::vector<std::vector<Vec2>>& cells);

  CrushSpec spec_;
  World world_;
  CrushState state_;
  std::string warning_;
};

}  // namespace breccia
