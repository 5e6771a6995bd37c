#include "protocol/biaxial.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "boundary/advance.hpp"
#include "measure/balance.hpp"
#include "protocol/assembly.hpp"
#include "step/critical_dt.hpp"
#include "step/walls.hpp"

namespace breccia {
namespace {

enum WallId { kBottom = 0, kRight = 1, kTop = 2, kLeft = 3 };

}  // namespace

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::compaction: return "compaction";
    case Stage::shear: return "shear";
    case Stage::done: return "done";
  }
  return "?";
}

BiaxialTest::BiaxialTest(const BiaxialSpec& spec) : spec_(spec), world_(build_assembly(spec)) {
  spec_.step.dt = world_.config.dt;  // derived from the assembly when dt_critical_fraction is set
  const TimeStepCheck c = check_time_step(world_);
  if (c.unsafe) throw std::invalid_argument(spec.name + ": " + c.message);
  if (c.warn) warning_ = spec.name + ": " + c.message;
  begin_compaction();
}

BiaxialTest::BiaxialTest(const BiaxialSpec& spec, World world, const BiaxialState& state)
    : spec_(spec), world_(std::move(world)), state_(state) {
  // Once a world exists, its config is the one home of dt, damping and the
  // run options: the spec's copy (saved in the protocol blob) only built it.
  spec_.step = world_.config;
  validate_spec(spec_);
  const auto& f = state_.flex;
  const auto nb = static_cast<std::int32_t>(world_.bodies.size());
  const auto nv = static_cast<std::int32_t>(world_.bodies.local.size());
  if (f.body.size() != f.vertex.size()) throw std::invalid_argument("biaxial state: perimeter lists differ in length");
  for (std::size_t k = 0; k < f.body.size(); ++k)
    if (f.body[k] < 0 || f.body[k] >= nb || f.vertex[k] < 0 || f.vertex[k] >= nv)
      throw std::invalid_argument("biaxial state: perimeter entry " + std::to_string(k) + " out of range");
  for (std::size_t k = 0; k < f.prev_body.size(); ++k)
    if (f.prev_body[k] < 0 || f.prev_body[k] >= nb)
      throw std::invalid_argument("biaxial state: fading perimeter entry " + std::to_string(k) + " out of range");
  if (spec_.boundary.kind == BoundaryKind::walls && world_.walls.size() < 4)
    throw std::invalid_argument("biaxial state: a walls test needs its four walls");
  if (world_.materials.empty()) throw std::invalid_argument("biaxial state: no material");
  if (spec_.boundary.kind == BoundaryKind::flexible) {
    world_.boundary.flex = state_.flex;
    schedule_boundary();
  }
}

// The stage's boundary schedule (boundary/advance.cpp applies it before each
// step): re-detection every 50 steps in compaction, 200 in shear unless the
// spec says; in compaction the confining stress ramps over the first
// min_steps (at least 2000) steps.
void BiaxialTest::schedule_boundary() {
  BoundaryLoads& b = world_.boundary;
  b.active = true;
  b.stage_start = world_.step - state_.stage_steps;
  b.redetect_every = spec_.boundary.redetect_every > 0 ? spec_.boundary.redetect_every
                     : state_.stage == Stage::compaction ? 50 : 200;
  b.target = spec_.compaction.sigma3;
  b.ramp_steps = state_.stage == Stage::compaction
                     ? static_cast<double>(std::max<std::int64_t>(2000, spec_.compaction.min_steps))
                     : 0.0;
}

void BiaxialTest::begin_compaction() {
  state_.stage = Stage::compaction;
  state_.stage_steps = 0;
  if (spec_.compaction.friction >= 0.0)
    for (Material& m : world_.materials) m.mu = spec_.compaction.friction;
  const double s3 = spec_.compaction.sigma3;
  if (spec_.boundary.kind == BoundaryKind::walls) {
    for (Wall& q : world_.walls) {
      q.mode = WallMode::stress;
      q.target_stress = s3;
    }
  } else {
    FlexibleBoundary& f = world_.boundary.flex;
    f.sectors = spec_.boundary.perimeter_sectors;
    f.sxx = s3;
    f.syy = 0.0;
    detect_perimeter(f, world_);
    // Rigid frictionless platens carry the axial stress from compaction on,
    // stress-servoed like the walls, and the flexible boundary only the
    // lateral one (boundary/advance.cpp). A round sample that met its platens
    // only at the start of shearing rested on a few grains, and its axial
    // stress fell to half of sigma3 at once (docs/validation.md section 5).
    place_platens();
    for (Wall& q : world_.walls) {
      q.mode = WallMode::stress;
      q.target_stress = s3;
    }
    schedule_boundary();
    state_.flex = f;
  }
}

// Two frictionless platens touching the sample's lowest and highest vertex.
void BiaxialTest::place_platens() {
  double y0 = 1e300, y1 = -1e300;
  const Bodies& b = world_.bodies;
  for (std::size_t i = 0; i < b.size(); ++i)
    for (std::int32_t v = b.vbegin[i]; v < b.vbegin[i] + b.vcount[i]; ++v) {
      const double y = b.y[i] + b.qs[i] * b.local[v].x + b.qc[i] * b.local[v].y;
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  const double width = assembly_extent(world_).width;
  world_.walls.clear();
  for (const auto& [n, off] : {std::pair{Vec2{0.0, 1.0}, y0}, std::pair{Vec2{0.0, -1.0}, -y1}}) {
    Wall q;
    q.normal = n;
    q.offset = off;
    apply_wall_settings(q, spec_.boundary);
    q.length = width;
    world_.walls.push_back(q);
  }
  invalidate_caches(world_);
}

void BiaxialTest::begin_shear() {
  state_.stage = Stage::shear;
  state_.stage_steps = 0;
  for (Material& m : world_.materials) m.mu = spec_.material.mu;
  state_.t0 = world_.time;
  const SampleGeometry g = geometry();
  state_.h0 = g.height;
  state_.w0 = g.width;
  state_.a0 = g.area;
  if (spec_.boundary.kind == BoundaryKind::flexible) {
    // The platens were placed in compaction; a checkpoint from before that
    // change has none.
    if (world_.walls.size() < 2) place_platens();
    world_.boundary.flex.syy = 0.0;
    schedule_boundary();
    state_.flex = world_.boundary.flex;
    state_.h0 = platen_gap();
  }
  // Platens close at a constant speed: engineering strain rate = rate.
  const double v = 0.5 * spec_.shear.strain_rate * state_.h0;
  for (Wall* q : platens()) {
    q->mode = WallMode::velocity;
    q->velocity = v;
  }
  invalidate_caches(world_);
}

std::vector<Wall*> BiaxialTest::platens() {
  if (spec_.boundary.kind == BoundaryKind::walls) return {&world_.walls[kBottom], &world_.walls[kTop]};
  if (world_.walls.size() >= 2) return {&world_.walls[0], &world_.walls[1]};
  return {};
}

double BiaxialTest::platen_gap() const {
  const auto& wl = world_.walls;
  if (spec_.boundary.kind == BoundaryKind::walls) return -wl[kTop].offset - wl[kBottom].offset;
  return wl.size() >= 2 ? -wl[1].offset - wl[0].offset : 0.0;
}

double BiaxialTest::axial_strain() const {
  if (state_.stage == Stage::compaction || state_.h0 <= 0.0) return 0.0;
  return (state_.h0 - platen_gap()) / state_.h0;
}

SampleGeometry BiaxialTest::geometry() const {
  SampleGeometry g;
  g.stage = static_cast<int>(state_.stage);
  if (spec_.boundary.kind == BoundaryKind::walls) {
    const auto& wl = world_.walls;
    const double x0 = wl[kLeft].offset, x1 = -wl[kRight].offset;
    const double y0 = wl[kBottom].offset, y1 = -wl[kTop].offset;
    g.width = x1 - x0;
    g.height = y1 - y0;
    g.area = g.width * g.height;
    g.sxx_boundary = 0.5 * (wl[kLeft].stress + wl[kRight].stress);
    g.syy_boundary = 0.5 * (wl[kBottom].stress + wl[kTop].stress);
  } else {
    const AssemblyExtent e = assembly_extent(world_);
    FlexibleBoundary f = world_.boundary.flex;
    // The blend of the loads the last step applied (boundary/advance.hpp).
    boundary_geometry(f, world_, perimeter_blend(world_.boundary, world_.step - 1));
    g.stress_area = f.area;
    g.width = e.width;
    g.height = e.height;
    g.area = e.area;
    // The stress the boundary applies (its forces are sigma . n l exactly).
    g.sxx_boundary = world_.boundary.flex.sxx;
    g.syy_boundary = world_.boundary.flex.syy;
    if (state_.stage == Stage::compaction && world_.walls.size() >= 2)
      g.syy_boundary = 0.5 * (world_.walls[0].stress + world_.walls[1].stress);
    if (state_.stage != Stage::compaction) {
      // Under the platens: the axial stress from the internal stress tensor,
      // scaled so that its lateral part is the applied sigma3 (the ratio does
      // not depend on the area the tensor is averaged over).
      // Only the stress tensor: a full sample (fragments, fabric) is not needed.
      const Tensor2 t = internal_stress(world_, g.stress_area > 0.0 ? g.stress_area : g.area);
      g.syy_boundary = t.xx > 0.0 ? world_.boundary.flex.sxx * t.yy / t.xx : 0.0;
    }
  }
  if (state_.stage != Stage::compaction && state_.h0 > 0.0) {
    g.axial_strain = (state_.h0 - platen_gap()) / state_.h0;
    g.volumetric_strain = (state_.a0 - g.area) / state_.a0;
  }
  return g;
}

bool BiaxialTest::compaction_done() {
  const auto& c = spec_.compaction;
  if (state_.stage_steps >= c.max_steps) return true;  // compaction_converged stays false
  if (state_.stage_steps < c.min_steps || state_.stage_steps % 100 != 0) return false;
  state_.unbalanced = unbalanced_ratio(world_);
  if (state_.unbalanced > c.balance) return false;
  const double s3 = c.sigma3;
  if (spec_.boundary.kind == BoundaryKind::walls) {
    for (const Wall& q : world_.walls)
      if (std::fabs(q.stress - s3) > c.tolerance * s3) return false;
    state_.compaction_converged = true;
    return true;
  }
  // Flexible: the applied lateral stress is sigma3 once the ramp is over; the
  // platens must hold sigma3 too.
  if (std::fabs(world_.boundary.flex.sxx - s3) > c.tolerance * s3) return false;
  for (Wall* q : platens())
    if (std::fabs(q->stress - s3) > c.tolerance * s3) return false;
  state_.compaction_converged = true;
  return true;
}

void BiaxialTest::step() {
  if (state_.stage == Stage::done) return;
  // The boundary's loads are a stage of the recorded step (schedule_boundary).
  advance(world_);
  ++state_.stage_steps;
  if (world_.boundary.active) state_.flex = world_.boundary.flex;
  if (state_.stage == Stage::compaction) {
    if (compaction_done()) begin_shear();
  } else if (state_.stage == Stage::shear) {
    const double e = axial_strain();
    if (!(std::fabs(e) < 1.0))
      throw std::runtime_error("shear diverged at step " + std::to_string(world_.step) + ": axial strain " +
                               std::to_string(e));
    if (e >= spec_.shear.final_strain) state_.stage = Stage::done;
  }
}

std::int64_t BiaxialTest::run_stage(std::int64_t max_steps) {
  const Stage s = state_.stage;
  std::int64_t n = 0;
  while (state_.stage == s && s != Stage::done && n < max_steps) {
    step();
    ++n;
  }
  return n;
}

double BiaxialTest::progress() const {
  switch (state_.stage) {
    case Stage::compaction:
      return std::min(1.0, static_cast<double>(state_.stage_steps) /
                               static_cast<double>(std::max<std::int64_t>(1, spec_.compaction.max_steps)));
    case Stage::shear: return std::clamp(axial_strain() / spec_.shear.final_strain, 0.0, 1.0);
    case Stage::done: return 1.0;
  }
  return 0.0;
}

}  // namespace breccia
