#include "protocol/crush.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "boundary/advance.hpp"
#include "geom/generate.hpp"
#include "geom/split.hpp"
#include "geom/trig.hpp"
#include "measure/fragments.hpp"
#include "measure/sample.hpp"
#include "protocol/assembly.hpp"
#include "step/build.hpp"
#include "step/critical_dt.hpp"
#include "step/weibull_strength.hpp"

namespace breccia {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

enum Platen { kBottom = 0, kTop = 1 };

// The largest fragment's share of the grain's area.
double largest_fragment_fraction(const World& w) {
  const std::vector<double> a = fragment_areas(world_fragments(w), w.bodies.area);
  double total = 0.0, largest = 0.0;
  for (const double x : a) {
    total += x;
    largest = std::max(largest, x);
  }
  return total > 0.0 ? largest / total : 1.0;
}

}  // namespace

const char* crush_end_name(CrushEnd e) {
  switch (e) {
    case CrushEnd::none: return "none";
    case CrushEnd::force_drop: return "force_drop";
    case CrushEnd::max_displacement: return "max_displacement";
    case CrushEnd::split: return "split";
  }
  return "?";
}

double crush_speed(const CrushSpec& s) {
  if (s.settings.platen_speed > 0.0) return s.settings.platen_speed;
  const auto& b = s.base.breakage;
  const double e_bond = b.lambda * b.width * s.base.material.kn;  // Pa: N/m per metre of thickness
  return s.settings.speed_fraction * b.strength.sigma_t / std::sqrt(s.base.material.density * e_bond);
}

std::uint64_t crush_seed(std::uint64_t seed, int size_index, int grain_index) {
  const std::uint64_t which = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(size_index)) << 32) |
                              static_cast<std::uint32_t>(grain_index);
  return mix64(seed ^ mix64(which));
}

std::vector<std::vector<Vec2>> crush_grain_cells(const CrushSpec& s) {
  validate_crush_spec(s);
  const auto& g = s.base.generation;
  const auto& b = s.base.breakage;
  Rng rng{crush_seed(g.seed, s.size_index, s.grain_index), 0};
  std::vector<Vec2> p = random_angular_polygon(rng, g.min_vertices, g.max_vertices, s.diameter);
  const double a = rng.uniform(0.0, 2.0 * std::numbers::pi);
  Rot q{det_cos(a), det_sin(a)};
  if (!s.settings.random_orientation) {
    // The longest edge, turned to point along +x: the polygon is
    // counter-clockwise, so its inside is then above the edge.
    Vec2 e{1.0, 0.0};
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Vec2 d = p[(k + 1) % p.size()] - p[k];
      if (dot(d, d) > dot(e, e) || k == 0) e = d;
    }
    const double l = length(e);
    q = Rot{e.x / l, -e.y / l};
  }
  for (Vec2& v : p) v = rotate(q, v);
  const int parts = b.k_min + static_cast<int>(rng.below(static_cast<std::uint32_t>(b.k_max - b.k_min + 1)));
  std::vector<std::vector<Vec2>> cells =
      b.method == SplitMethod::voronoi ? split_voronoi(p, parts, rng) : split_chords(p, parts, rng);
  if (!check_tiling(p, cells).empty()) cells = {p};  // as the biaxial test: a failed split stays whole
  return cells;
}

void validate_crush_spec(const CrushSpec& s) {
  validate_spec(s.base);
  const auto& b = s.base.breakage;
  const auto& c = s.settings;
  require(b.enabled, "breakage must be on to crush a grain (series breakage = false)");
  require(!b.unbreakable, "the bonds never break (series B-inf): a crush needs breakable bonds");
  require(b.k_min >= 2, "subparticles must be at least 2: a grain of one cell cannot split");
  require(std::isfinite(s.diameter) && s.diameter > 0.0, "crush diameter must be > 0 (m)");
  require(s.size_index >= 0 && s.grain_index >= 0, "crush size and grain indices must be >= 0");
  require(c.platen_speed >= 0.0 && c.platen_speed < 1e3, "crush.platen_speed_m_s must be in [0, 1e3) m/s");
  require(c.speed_fraction > 0.0 && c.speed_fraction <= 1.0, "crush.speed_fraction must be in (0, 1]");
  require(c.platen_friction >= 0.0 && c.platen_friction <= 10.0, "crush.platen_friction must be in [0, 10]");
  require(c.force_drop > 0.0 && c.force_drop < 1.0, "crush.force_drop must be in (0, 1)");
  require(c.split_fraction > 0.0 && c.split_fraction <= 1.0, "crush.split_fraction must be in (0, 1]");
  require(c.max_displacement > 0.0 && c.max_displacement <= 0.9, "crush.max_displacement must be in (0, 0.9]");
  require(c.dt_fraction > 0.0 && c.dt_fraction <= 1.0, "crush.dt_fraction must be in (0, 1]");
  require(c.sample_every >= 0, "crush.sample_every must be >= 0");
}

CrushTest::CrushTest(const CrushSpec& spec) : spec_(spec) { build(crush_grain_cells(spec)); }

CrushTest::CrushTest(const CrushSpec& spec, const std::vector<std::vector<Vec2>>& cells) : spec_(spec) {
  validate_crush_spec(spec);
  build(cells);
}

CrushTest::CrushTest(const CrushSpec& spec, World world, const CrushState& state)
    : spec_(spec), world_(std::move(world)), state_(state) {
  validate_crush_spec(spec_);
  // The world's config is the one home of dt and the run options once it exists.
  spec_.base.step = world_.config;
  if (world_.walls.size() != 2) throw std::invalid_argument("crush state: a crush needs its two platens");
  if (world_.materials.empty() || world_.bodies.size() == 0) throw std::invalid_argument("crush state: no grain");
  if (!(state_.gap0 > 0.0) || !(state_.speed > 0.0) || static_cast<std::uint8_t>(state_.stage) > 1 ||
      static_cast<std::uint8_t>(state_.end) > 3)
    throw std::invalid_argument("crush state: gap, speed, stage or end out of range");
}

void CrushTest::build(const std::vector<std::vector<Vec2>>& cells) {
  World& w = world_;
  const BiaxialSpec& b = spec_.base;
  w.config = b.step;
  const std::int32_t mat = add_material(w, b.material);
  BondSpec bs;
  bs.strength = add_bond_strength(w, b.breakage.strength);
  bs.lambda = b.breakage.lambda;
  bs.min_edge_fraction = b.breakage.min_edge_fraction;
  bs.width = b.breakage.width;
  add_base_particle(w, cells, mat, bs);
  // The material's bond strength law, applied once the grain is built and
  // before anything reads a strength: each bond's sigma_t, sigma_c and c get
  // a Weibull factor whose median follows the grain's diameter, drawn from
  // the grain's own stream, so that no two grains share their factors.
  // Uniform strengths (the law off) leave the bonds as built.
  const WeibullStrength& law = b.breakage.weibull;
  if (law.on())
    apply_weibull_strengths(w, base_diameters(w), law,
                            weibull_stream(crush_seed(b.generation.seed, spec_.size_index, spec_.grain_index)));
  if (w.bonds.size() == 0)
    throw std::invalid_argument("the grain has no bonds: its cells share no edge longer than "
                                "min_bond_edge_fraction of its size");
  double ylo = 1e300, yhi = -1e300;
  for (const auto& c : cells)
    for (const Vec2 v : c) {
      ylo = std::min(ylo, v.y);
      yhi = std::max(yhi, v.y);
    }
  state_ = CrushState{};
  state_.gap0 = yhi - ylo;
  state_.speed = crush_speed(spec_);
  // Platens touching the grain's lowest and highest vertex, closing at the
  // speed; their length is d, so a platen's `stress` is F / d.
  for (const Platen k : {kBottom, kTop}) {
    Wall q;
    q.normal = k == kBottom ? Vec2{0.0, 1.0} : Vec2{0.0, -1.0};
    q.offset = k == kBottom ? ylo : -yhi;
    q.mode = WallMode::velocity;
    q.velocity = state_.speed;
    q.mu = spec_.settings.platen_friction;
    q.material = mat;
    q.length = spec_.diameter;
    w.walls.push_back(q);
  }
  // dt from the grain's own critical step: a small grain of many cells needs
  // a far smaller step than the series' dt, made for the biaxial sizes.
  w.config.dt = derived_time_step(w, spec_.settings.dt_fraction);
  spec_.base.step.dt = w.config.dt;
  const TimeStepCheck again = check_time_step(w);
  if (again.warn) warning_ = spec_.base.name + ": " + again.message;
  invalidate_caches(w);
}

double CrushTest::force() const {
  return 0.5 * (world_.walls[kBottom].force_n + world_.walls[kTop].force_n);
}

double CrushTest::displacement() const {
  const double gap = -world_.walls[kTop].offset - world_.walls[kBottom].offset;
  return state_.gap0 - gap;
}

double CrushTest::progress() const {
  if (done()) return 1.0;
  return std::clamp(displacement() / (spec_.settings.max_displacement * spec_.diameter), 0.0, 1.0);
}

void CrushTest::step() {
  if (done()) return;
  advance(world_);
  ++state_.steps;
  const double f = force(), u = displacement();
  if (!std::isfinite(f)) throw std::runtime_error("crush diverged at step " + std::to_string(world_.step));
  if (f > state_.peak_force) {
    state_.peak_force = f;
    state_.peak_displacement = u;
    state_.peak_step = world_.step;
  }
  if (state_.first_break_step < 0 && !world_.breaks.empty()) {
    state_.first_break_step = world_.step;
    state_.first_break_force = f;
    state_.first_break_displacement = u;
  }
  // (A bond that broke in this step has the step's number before the count moved on.)
  if (!world_.breaks.empty() && world_.breaks.back().step + 1 == world_.step)
    state_.largest_fragment = largest_fragment_fraction(world_);
  // The major split: the force has fallen by force_drop from its peak after
  // a bond broke (a grain that slips or turns on its platens before any bond
  // breaks drops its force too, and is not split), or the grain is in
  // pieces none of which holds split_fraction of it.
  if (state_.first_break_step >= 0 && f < (1.0 - spec_.settings.force_drop) * state_.peak_force) {
    state_.stage = CrushStage::done;
    state_.end = CrushEnd::force_drop;
  } else if (state_.largest_fragment < spec_.settings.split_fraction) {
    state_.stage = CrushStage::done;
    state_.end = CrushEnd::split;
  } else if (u >= spec_.settings.max_displacement * spec_.diameter) {
    state_.stage = CrushStage::done;
    state_.end = CrushEnd::max_displacement;
  }
}

}  // namespace breccia
