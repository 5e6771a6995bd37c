#include "protocol/oedometer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "boundary/advance.hpp"
#include "measure/balance.hpp"
#include "measure/fractal.hpp"
#include "measure/grading.hpp"
#include "measure/sample.hpp"
#include "protocol/assembly.hpp"
#include "step/critical_dt.hpp"

namespace breccia {
namespace {

enum WallId { kBottom = 0, kRight = 1, kTop = 2, kLeft = 3 };

// Einav's ultimate grading in 2D: the exponent of the area passing, 2 - D_2D
// with D_2D = 2.5 - 1 = 1.5 (a planar section of a fractal set of dimension
// D has dimension D - 1), the 3D curve's 3 - 2.5 (docs/model.md section 10).
constexpr double kUltimateExponent = 0.5;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

GradingCurve grading_of(const World& w, const Fragments& fr, const std::vector<double>& sieves) {
  const std::vector<double> d = fragment_equivalent_diameters(fr, w.bodies.area);
  const std::vector<double> a = fragment_areas(fr, w.bodies.area);
  std::vector<GradingItem> items;
  for (std::size_t k = 0; k < d.size(); ++k) items.push_back({d[k], a[k]});
  return grading_curve(items, sieves);
}

}  // namespace

std::vector<double> log_stage_stresses(double start, double end, int per_doubling) {
  if (!(start > 0.0) || !(end >= start) || !std::isfinite(end) || per_doubling < 1 || per_doubling > 64)
    throw std::invalid_argument("log_stage_stresses: needs 0 < start <= end and 1 <= per_doubling <= 64");
  std::vector<double> s;
  const double steps = std::log2(end / start) * per_doubling;
  const auto n = static_cast<int>(std::floor(steps + 1e-9));
  if (n > 1000) throw std::invalid_argument("log_stage_stresses: more than 1000 stages");
  for (int k = 0; k <= n; ++k) s.push_back(start * std::exp2(static_cast<double>(k) / per_doubling));
  if (std::fabs(steps - n) < 1e-9) s.back() = end;  // exact when end is on the list
  return s;
}

std::vector<double> oedometer_targets(const OedometerSettings& s) {
  std::vector<double> t = s.stresses;
  if (s.stresses.empty()) return t;
  const double floor = s.unload_to > 0.0 ? s.unload_to : s.stresses.front();
  for (std::size_t k = s.stresses.size() - 1; k-- > 0;)
    if (s.stresses[k] > floor) t.push_back(s.stresses[k]);
  if (floor < s.stresses.back()) t.push_back(floor);
  return t;
}

void validate_oedometer_spec(const OedometerSpec& s) {
  validate_spec(s.base);
  const OedometerSettings& o = s.settings;
  require(o.stresses.size() >= 2, "oedometer.stresses_mpa must hold two stages or more");
  for (std::size_t k = 0; k < o.stresses.size(); ++k) {
    require(std::isfinite(o.stresses[k]) && o.stresses[k] > 0.0, "oedometer.stresses_mpa must be > 0 (MPa)");
    require(k == 0 || o.stresses[k] > o.stresses[k - 1], "oedometer.stresses_mpa must rise (each stage above the last)");
  }
  require(o.unload_to == 0.0 || (o.unload_to >= o.stresses.front() && o.unload_to < o.stresses.back()),
          "oedometer.unload_to_mpa must be 0 (the first stage) or in [first, last) of the stages");
  require(o.tolerance > 0.0 && o.tolerance <= 0.5, "oedometer.tolerance must be in (0, 0.5]");
  require(o.balance > 0.0 && o.balance <= 1.0, "oedometer.balance must be in (0, 1]");
  require(o.min_stage_steps >= 0 && o.max_stage_steps >= std::max<std::int64_t>(1, o.min_stage_steps),
          "oedometer.max_stage_steps must be >= min_stage_steps >= 0 (and >= 1)");
  require(o.sieves >= 4 && o.sieves <= 200, "oedometer.sieves must be in [4, 200]");
  require(s.base.boundary.kind == BoundaryKind::walls,
          "boundary.kind must be \"walls\" for an oedometer (its box is four rigid walls)");
  require(s.base.step.gravity.x == 0.0 && s.base.step.gravity.y == 0.0,
          "simulation.gravity must be [0, 0] for an oedometer (its stresses are the walls', without self-weight)");
}

OedometerTest::OedometerTest(const OedometerSpec& spec) : spec_(spec) {
  validate_oedometer_spec(spec_);
  spec_.base.compaction.sigma3 = spec_.settings.stresses.front();
  world_ = build_assembly(spec_.base);
  spec_.base.step.dt = world_.config.dt;
  targets_ = oedometer_targets(spec_.settings);
  const TimeStepCheck c = check_time_step(world_);
  if (c.unsafe) throw std::invalid_argument(spec_.base.name + ": " + c.message);
  if (c.warn) warning_ = spec_.base.name + ": " + c.message;
  // The grading's sieves and the solids, from the generated assembly.
  const Bodies& b = world_.bodies;
  state_.d_cut = 1e300;
  for (std::size_t i = 0; i < b.size(); ++i) {
    state_.solid_area += b.area[i];
    state_.d_cut = std::min(state_.d_cut, std::sqrt(4.0 * b.area[i] / std::numbers::pi));
  }
  const Fragments fr = world_fragments(world_);
  const std::vector<double> d = fragment_equivalent_diameters(fr, b.area);
  const double dmax = *std::max_element(d.begin(), d.end());
  // A sample of equal grains of one cell each: the sieves still span a range.
  state_.sieves = log_spaced_sieves(state_.d_cut, std::max(1.05 * dmax, 1.1 * state_.d_cut), spec_.settings.sieves);
  state_.initial_passing = grading_of(world_, fr, state_.sieves).percent_passing;
  begin_stage();
}

OedometerTest::OedometerTest(const OedometerSpec& spec, World world, const OedometerState& state)
    : spec_(spec), world_(std::move(world)), state_(state) {
  validate_oedometer_spec(spec_);
  spec_.base.step = world_.config;  // the world's config is the one home of dt once it exists
  targets_ = oedometer_targets(spec_.settings);
  if (world_.walls.size() != 4) throw std::invalid_argument("oedometer state: an oedometer needs its four walls");
  if (world_.materials.empty() || world_.bodies.size() == 0) throw std::invalid_argument("oedometer state: no grains");
  if (state_.stage < 0 || state_.stage > static_cast<int>(targets_.size()) || state_.stage_steps < 0 ||
      state_.sieves.size() < 2 || state_.initial_passing.size() != state_.sieves.size() ||
      !(state_.solid_area > 0.0) || !(state_.d_cut > 0.0) || state_.d_cut != state_.sieves.front())
    throw std::invalid_argument("oedometer state: stage, sieves or solids out of range");
  for (const OedometerRecord& r : state_.records)
    if (r.passing.size() != state_.sieves.size())
      throw std::invalid_argument("oedometer state: a stage's grading is not on the sieves");
}

// Stage 0 compacts: all four walls servoed to the first stress, with the
// compaction's friction. Then the bottom and the lateral walls stand still
// and the top platen alone is servoed to the stage's stress.
void OedometerTest::begin_stage() {
  std::vector<Wall>& wl = world_.walls;
  if (state_.stage == 0) {
    if (spec_.base.compaction.friction >= 0.0)
      for (Material& m : world_.materials) m.mu = spec_.base.compaction.friction;
    for (Wall& q : wl) {
      q.mode = WallMode::stress;
      q.target_stress = target();
    }
    return;
  }
  for (Material& m : world_.materials) m.mu = spec_.base.material.mu;
  for (const int k : {kBottom, kLeft, kRight}) {
    wl[k].mode = WallMode::velocity;
    wl[k].velocity = 0.0;
  }
  wl[kTop].mode = WallMode::stress;
  wl[kTop].target_stress = target();
}

bool OedometerTest::balanced() const {
  const bool compaction = state_.stage == 0;
  const double balance = compaction ? spec_.base.compaction.balance : spec_.settings.balance;
  const double tol = compaction ? spec_.base.compaction.tolerance : spec_.settings.tolerance;
  if (unbalanced_ratio(world_) > balance) return false;
  const double s = target();
  for (std::size_t k = 0; k < world_.walls.size(); ++k)
    if ((compaction || k == kTop) && std::fabs(world_.walls[k].stress - s) > tol * s) return false;
  return true;
}

OedometerRecord OedometerTest::measure() const {
  const std::vector<Wall>& wl = world_.walls;
  OedometerRecord r;
  r.stage = state_.stage;
  r.unloading = state_.stage >= static_cast<int>(spec_.settings.stresses.size());
  r.target = target();
  r.width = -wl[kRight].offset - wl[kLeft].offset;
  r.height = -wl[kTop].offset - wl[kBottom].offset;
  const double box = r.width * r.height;
  r.porosity = 1.0 - state_.solid_area / box;
  r.void_ratio = box / state_.solid_area - 1.0;
  r.sigma_v = wl[kTop].stress;
  r.sigma_v_bottom = wl[kBottom].stress;
  r.sigma_h = 0.5 * (wl[kLeft].stress + wl[kRight].stress);
  r.k0 = r.sigma_v > 0.0 ? r.sigma_h / r.sigma_v : 0.0;
  for (std::size_t k = 0; k < world_.bonds.size(); ++k) r.bonds_broken += !world_.bonds.intact(k);
  const Fragments fr = world_fragments(world_);
  r.fragments = fr.count;
  const GradingCurve now = grading_of(world_, fr, state_.sieves);
  r.passing = now.percent_passing;
  const GradingCurve first{state_.sieves, state_.initial_passing};
  r.hardin_br = hardin_br(first, now, state_.d_cut);
  r.einav_br = einav_br(first, now, fractal_grading(state_.sieves, kUltimateExponent), state_.d_cut);
  r.fractal_dimension = fractal_dimension(fragment_equivalent_diameters(fr, world_.bodies.area)).dimension;
  r.unbalanced = unbalanced_ratio(world_);
  r.steps = state_.stage_steps;
  r.step = world_.step;
  return r;
}

void OedometerTest::step() {
  if (done()) return;
  advance(world_);
  ++state_.stage_steps;
  const double top = world_.walls[kTop].stress;
  if (!std::isfinite(top) || !(world_.walls[kTop].offset + world_.walls[kBottom].offset < 0.0))
    throw std::runtime_error("oedometer diverged at step " + std::to_string(world_.step));
  // Balanced every 100 steps from the stage's least steps on, or at its cap.
  const bool compaction = state_.stage == 0;
  const std::int64_t lo = compaction ? spec_.base.compaction.min_steps : spec_.settings.min_stage_steps;
  const std::int64_t hi = compaction ? spec_.base.compaction.max_steps : spec_.settings.max_stage_steps;
  const std::int64_t n = state_.stage_steps;
  const bool ok = n >= lo && n % 100 == 0 && balanced();
  if (!ok && n < hi) return;
  OedometerRecord r = measure();
  r.balanced = ok;
  state_.records.push_back(std::move(r));
  ++state_.stage;
  state_.stage_steps = 0;
  if (!done()) begin_stage();
}

double OedometerTest::progress() const {
  const auto n = static_cast<double>(targets_.size());
  if (done()) return 1.0;
  const std::int64_t cap = state_.stage == 0 ? spec_.base.compaction.max_steps : spec_.settings.max_stage_steps;
  return (state_.stage + std::min(1.0, static_cast<double>(state_.stage_steps) / static_cast<double>(cap))) / n;
}

}  // namespace breccia
