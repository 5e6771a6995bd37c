// C API: building a world (materials, polygons, base particles, bonds, walls),
// its configuration, and the time step.
#include <algorithm>
#include <cstring>
#include <vector>

#include "internal.hpp"
#include "geom/clip.hpp"
#include "geom/polygon.hpp"
#include "geom/split.hpp"
#include "step/build.hpp"
#include "step/critical_dt.hpp"

using namespace breccia;
using namespace breccia::capi;

namespace {

std::vector<Vec2> read_vertices(const double* xy, std::int64_t first, std::int64_t n, const char* name) {
  std::vector<Vec2> v(static_cast<std::size_t>(n));
  for (std::int64_t k = 0; k < n; ++k) {
    const double x = xy[2 * (first + k)], y = xy[2 * (first + k) + 1];
    if (!std::isfinite(x) || !std::isfinite(y))
      fail(BRC_INVALID_ARGUMENT, std::string(name) + ": vertex " + std::to_string(first + k) +
                                     " is not finite (" + num(x) + ", " + num(y) + ")");
    v[static_cast<std::size_t>(k)] = {x, y};
  }
  return v;
}

void vertex_count_ok(std::int32_t n, const char* name) {
  if (n < kMinVertices || n > kMaxVertices)
    fail(BRC_INVALID_ARGUMENT, std::string(name) + " must be in " + std::to_string(kMinVertices) + ".." +
                                   std::to_string(kMaxVertices) + " (got " + std::to_string(n) + ")");
}

void material_ok(const World& w, std::int32_t m) {
  id_ok(m, static_cast<std::int64_t>(w.materials.size()), "material id");
}

/// A valid polygon whose mass, moment of inertia and their inverses are
/// ordinary (normal, finite) numbers: a tiny area times a tiny density
/// underflows to a subnormal mass whose inverse is infinite.
void body_ok(const World& w, const std::vector<Vec2>& v, std::int32_t material, const std::string& name) {
  const std::string err = validate_polygon(v);
  if (!err.empty()) fail(BRC_INVALID_ARGUMENT, name + ": invalid polygon: " + err);
  const MassProps mp = mass_properties(v);
  const double rho = w.materials[static_cast<std::size_t>(material)].density;
  const double m = rho * mp.area, j = rho * mp.polar_moment;
  if (!std::isnormal(mp.area) || !std::isnormal(m) || !std::isnormal(j) || !std::isfinite(1.0 / m) ||
      !std::isfinite(1.0 / j))
    fail(BRC_INVALID_ARGUMENT, name + ": area " + num(mp.area) + " m^2 with density " + num(rho) +
                                   " kg/m^3 gives mass " + num(m) + " kg and moment of inertia " + num(j) +
                                   " kg m^2, outside the range of ordinary doubles");
}

/// Parts of one base particle tile it: they may share edges, never overlap
/// (bonded parts that overlap would push apart at once with contact forces
/// their bonds were never meant to hold).
void parts_disjoint(const std::vector<std::vector<Vec2>>& parts) {
  struct Box {
    double x0, y0, x1, y1;
  };
  std::vector<Box> box;
  std::vector<double> area;
  for (const auto& p : parts) {
    Box b{p[0].x, p[0].y, p[0].x, p[0].y};
    for (const Vec2 v : p) b = {std::min(b.x0, v.x), std::min(b.y0, v.y), std::max(b.x1, v.x), std::max(b.y1, v.y)};
    box.push_back(b);
    area.push_back(signed_area(p));
  }
  for (std::size_t a = 0; a < parts.size(); ++a)
    for (std::size_t b = a + 1; b < parts.size(); ++b) {
      if (box[a].x1 <= box[b].x0 || box[b].x1 <= box[a].x0 || box[a].y1 <= box[b].y0 || box[b].y1 <= box[a].y0)
        continue;
      Overlap o;
      // Rounding along a shared edge leaves a sliver of ~1e-16 of the area.
      if (overlap_convex(parts[a].data(), static_cast<int>(parts[a].size()), parts[b].data(),
                         static_cast<int>(parts[b].size()), o) &&
          o.area > 1e-9 * std::min(area[a], area[b]))
        fail(BRC_INVALID_ARGUMENT, "parts " + std::to_string(a) + " and " + std::to_string(b) + " overlap (area " +
                                       num(o.area) + " m^2): the parts of a base particle must not overlap");
    }
}

struct BaseSpec {
  std::int32_t material;
  BondSpec bond;
};

BaseSpec read_base_def(const World& w, const brc_base_particle_def* def) {
  need(def, "def");
  if (def->cookie != kCookieBaseParticle)
    fail(BRC_INVALID_ARGUMENT, "def not initialised (fill it with brc_base_particle_def_default first)");
  material_ok(w, def->material);
  id_ok(def->bond_strength, static_cast<std::int64_t>(w.bond_strengths.size()), "def.bond_strength id");
  positive(def->lambda, "def.lambda");
  if (!std::isfinite(def->min_edge_fraction) || def->min_edge_fraction < 0.0 || def->min_edge_fraction >= 1.0)
    fail(BRC_INVALID_ARGUMENT, "def.min_edge_fraction must be in [0, 1) (got " + num(def->min_edge_fraction) + ")");
  BaseSpec s;
  s.material = def->material;
  s.bond.strength = def->bond_strength;
  s.bond.lambda = def->lambda;
  s.bond.min_edge_fraction = def->min_edge_fraction;
  return s;
}

void put_base_def(Call& c, const brc_base_particle_def* d) {
  c.f64(d->lambda).f64(d->min_edge_fraction).u64(d->seed).i32(d->material).i32(d->bond_strength).i32(d->split).i32(
      d->pieces);
}

void set_outputs(const World& w, std::int32_t first, std::int32_t* out_first, std::int32_t* out_count) {
  if (out_first) *out_first = first;
  if (out_count) *out_count = static_cast<std::int32_t>(w.bodies.size()) - first;
}

/// Bodies, bonds and walls of a protocol world belong to its controllers,
/// which index them: adding to them mid-test is refused.
void structure_ok(const brc_world* h) {
  if (h->is_protocol())
    fail(BRC_STATE_ERROR, "a protocol world's bodies, bonds and walls are set up by its test; "
                          "they cannot be added to");
}

void wall_ok(const World& w, std::int32_t wall) { id_ok(wall, static_cast<std::int64_t>(w.walls.size()), "wall id"); }

}  // namespace

extern "C" {

brc_status brc_world_add_material(brc_world* world, const brc_material_def* def, int32_t* out_id) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    need(def, "def");
    need(out_id, "out_id");
    if (def->cookie != kCookieMaterial)
      fail(BRC_INVALID_ARGUMENT, "def not initialised (fill it with brc_material_def_default first)");
    positive(def->density, "def.density (kg/m^3)");
    positive(def->kn, "def.kn (N/m)");
    positive(def->ks, "def.ks (N/m)");
    nonnegative(def->mu, "def.mu");
    Material m;
    m.density = def->density;
    m.kn = def->kn;
    m.ks = def->ks;
    m.mu = def->mu;
    *out_id = add_material(h->world(), m);
    journal(h, Call(api).f64(m.density).f64(m.kn).f64(m.ks).f64(m.mu), false);
  });
}

brc_status brc_world_add_bond_strength(brc_world* world, const brc_bond_strength_def* def, int32_t* out_id) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    need(def, "def");
    need(out_id, "out_id");
    if (def->cookie != kCookieBondStrength)
      fail(BRC_INVALID_ARGUMENT, "def not initialised (fill it with brc_bond_strength_def_default first)");
    positive(def->sigma_t, "def.sigma_t (Pa)");
    positive(def->sigma_c, "def.sigma_c (Pa)");
    nonnegative(def->cohesion, "def.cohesion (Pa)");
    nonnegative(def->mu_b, "def.mu_b");
    BondStrength s;
    s.sigma_t = def->sigma_t;
    s.sigma_c = def->sigma_c;
    s.cohesion = def->cohesion;
    s.mu_b = def->mu_b;
    *out_id = add_bond_strength(h->world(), s);
    journal(h, Call(api).f64(s.sigma_t).f64(s.sigma_c).f64(s.cohesion).f64(s.mu_b), false);
  });
}

brc_status brc_world_add_polygon(brc_world* world, const double* xy, int32_t vertex_count, int32_t material,
                                 int32_t* out_body) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    structure_ok(h);
    need(xy, "xy");
    need(out_body, "out_body");
    vertex_count_ok(vertex_count, "vertex_count");
    material_ok(h->world(), material);
    const std::vector<Vec2> v = read_vertices(xy, 0, vertex_count, "xy");
    body_ok(h->world(), v, material, "xy");
    *out_body = add_polygon_body(h->world(), v, material);
    journal(h, Call(api).array(xy, 2 * static_cast<std::int64_t>(vertex_count)).i32(vertex_count).i32(material),
            true);
  });
}

brc_status brc_world_add_base_particle(brc_world* world, const double* xy, int32_t vertex_count,
                                       const brc_base_particle_def* def, int32_t* out_first_body,
                                       int32_t* out_body_count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    structure_ok(h);
    need(xy, "xy");
    vertex_count_ok(vertex_count, "vertex_count");
    const BaseSpec spec = read_base_def(h->world(), def);
    if (def->split < BRC_SPLIT_NONE || def->split > BRC_SPLIT_CHORDS)
      fail(BRC_INVALID_ARGUMENT, "def.split must be a BRC_SPLIT_* value (got " + std::to_string(def->split) + ")");
    if (def->pieces < 1 || def->pieces > 64)
      fail(BRC_INVALID_ARGUMENT, "def.pieces must be in 1..64 (got " + std::to_string(def->pieces) + ")");
    const std::vector<Vec2> base = read_vertices(xy, 0, vertex_count, "xy");
    body_ok(h->world(), base, spec.material, "xy");
    std::vector<std::vector<Vec2>> parts;
    Rng rng{def->seed, 0};
    if (def->split == BRC_SPLIT_NONE || def->pieces == 1)
      parts.push_back(base);
    else if (def->split == BRC_SPLIT_VORONOI)
      parts = split_voronoi(base, def->pieces, rng);
    else
      parts = split_chords(base, def->pieces, rng);
    for (std::size_t k = 0; k < parts.size(); ++k) body_ok(h->world(), parts[k], spec.material, "part " + std::to_string(k));
    const std::int32_t first = add_base_particle(h->world(), parts, spec.material, spec.bond);
    set_outputs(h->world(), first, out_first_body, out_body_count);
    Call c(api);
    c.array(xy, 2 * static_cast<std::int64_t>(vertex_count)).i32(vertex_count);
    put_base_def(c, def);
    journal(h, c, true);
  });
}

brc_status brc_world_add_base_particle_parts(brc_world* world, const double* xy, const int32_t* part_offsets,
                                             int32_t part_count, const brc_base_particle_def* def,
                                             int32_t* out_first_body, int32_t* out_body_count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    structure_ok(h);
    need(xy, "xy");
    need(part_offsets, "part_offsets");
    if (part_count < 1 || part_count > 4096)
      fail(BRC_INVALID_ARGUMENT, "part_count must be in 1..4096 (got " + std::to_string(part_count) + ")");
    const BaseSpec spec = read_base_def(h->world(), def);
    if (part_offsets[0] != 0) fail(BRC_INVALID_ARGUMENT, "part_offsets[0] must be 0");
    std::vector<std::vector<Vec2>> parts(static_cast<std::size_t>(part_count));
    for (std::int32_t k = 0; k < part_count; ++k) {
      const std::int64_t a = part_offsets[k], b = part_offsets[k + 1];
      const std::int64_t n = b - a;
      if (n < kMinVertices || n > kMaxVertices)
        fail(BRC_INVALID_ARGUMENT, "part " + std::to_string(k) + " has " + std::to_string(n) +
                                       " vertices (part_offsets must increase by 3..16)");
      parts[static_cast<std::size_t>(k)] = read_vertices(xy, a, n, "xy");
      body_ok(h->world(), parts[static_cast<std::size_t>(k)], spec.material, "part " + std::to_string(k));
    }
    parts_disjoint(parts);
    const std::int32_t first = add_base_particle(h->world(), parts, spec.material, spec.bond);
    set_outputs(h->world(), first, out_first_body, out_body_count);
    Call c(api);
    c.array(xy, 2 * static_cast<std::int64_t>(part_offsets[part_count]))
        .array(part_offsets, static_cast<std::int64_t>(part_count) + 1)
        .i32(part_count);
    put_base_def(c, def);
    journal(h, c, true);
  });
}

brc_status brc_world_add_bond(brc_world* world, int32_t i, int32_t j, double x0, double y0, double x1, double y1,
                              double kn, double ks, int32_t strength, int32_t* out_bond) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    structure_ok(h);
    const auto n = static_cast<std::int64_t>(h->world().bodies.size());
    id_ok(i, n, "body i");
    id_ok(j, n, "body j");
    if (i == j) fail(BRC_INVALID_ARGUMENT, "a bond needs two distinct bodies (i == j == " + std::to_string(i) + ")");
    id_ok(strength, static_cast<std::int64_t>(h->world().bond_strengths.size()), "bond strength id");
    finite(x0, "x0 (m)");
    finite(y0, "y0 (m)");
    finite(x1, "x1 (m)");
    finite(y1, "y1 (m)");
    positive(kn, "kn (N/m)");
    positive(ks, "ks (N/m)");
    const std::int32_t b = add_bond(h->world(), i, j, {x0, y0}, {x1, y1}, kn, ks, strength);
    if (out_bond) *out_bond = b;
    journal(h, Call(api).i32(i).i32(j).f64(x0).f64(y0).f64(x1).f64(y1).f64(kn).f64(ks).i32(strength), true);
  });
}

brc_status brc_world_add_box_walls(brc_world* world, double x0, double y0, double x1, double y1, int32_t material,
                                   int32_t* out_first_wall) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    structure_ok(h);
    finite(x0, "x0 (m)");
    finite(y0, "y0 (m)");
    finite(x1, "x1 (m)");
    finite(y1, "y1 (m)");
    if (!(x1 > x0) || !(y1 > y0))
      fail(BRC_INVALID_ARGUMENT, "the box needs x1 > x0 and y1 > y0 (got [" + num(x0) + ", " + num(x1) + "] x [" +
                                     num(y0) + ", " + num(y1) + "])");
    material_ok(h->world(), material);
    const auto first = static_cast<std::int32_t>(h->world().walls.size());
    add_box_walls(h->world(), x0, y0, x1, y1, material);
    if (out_first_wall) *out_first_wall = first;
    journal(h, Call(api).f64(x0).f64(y0).f64(x1).f64(y1).i32(material), true);
  });
}

brc_status brc_world_set_wall(brc_world* world, int32_t wall, int32_t mode, double velocity, double target_stress) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    wall_ok(h->world(), wall);
    if (mode != BRC_WALL_VELOCITY && mode != BRC_WALL_STRESS)
      fail(BRC_INVALID_ARGUMENT, "mode must be BRC_WALL_VELOCITY or BRC_WALL_STRESS (got " + std::to_string(mode) + ")");
    finite(velocity, "velocity (m/s)");
    finite(target_stress, "target_stress (Pa)");
    Wall& q = h->world().walls[static_cast<std::size_t>(wall)];
    q.mode = static_cast<WallMode>(mode);
    q.velocity = velocity;
    q.target_stress = target_stress;
    journal(h, Call(api).i32(wall).i32(mode).f64(velocity).f64(target_stress), false);
  });
}

brc_status brc_world_set_wall_servo(brc_world* world, int32_t wall, double servo_alpha, double max_speed, double mu) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    wall_ok(h->world(), wall);
    if (!std::isfinite(servo_alpha) || servo_alpha <= 0.0 || servo_alpha > 1.0)
      fail(BRC_INVALID_ARGUMENT, "servo_alpha must be in (0, 1] (got " + num(servo_alpha) + ")");
    positive(max_speed, "max_speed (m/s)");
    nonnegative(mu, "mu");
    Wall& q = h->world().walls[static_cast<std::size_t>(wall)];
    q.servo_alpha = servo_alpha;
    q.max_speed = max_speed;
    q.mu = mu;
    journal(h, Call(api).i32(wall).f64(servo_alpha).f64(max_speed).f64(mu), false);
  });
}

brc_status brc_world_get_config(const brc_world* world, brc_config* out) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    need(out, "out");
    brc_config c;
    std::memset(&c, 0, sizeof c);
    from_step_config(h->world().config, c);
    *out = c;
  });
}

brc_status brc_world_set_config(brc_world* world, const brc_config* config) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    need(config, "config");
    const StepConfig s = to_step_config(*config);
    h->world().config = s;
    invalidate_caches(h->world());  // the skin may have changed
    journal(h,
            Call(api)
                .f64(s.dt)
                .f64(s.damp_t)
                .f64(s.damp_r)
                .f64(s.gravity.x)
                .f64(s.gravity.y)
                .f64(s.skin)
                .f64(s.dt_safety)
                .i32(config->contact_law)
                .i32(s.threads)
                .i32(config->simd),
            true);
  });
}

brc_status brc_world_check_time_step(const brc_world* world, brc_time_step_check* out) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    need(out, "out");
    const TimeStepCheck c = check_time_step(h->world());
    brc_time_step_check r;
    std::memset(&r, 0, sizeof r);
    r.dt = h->world().config.dt;
    r.dt_critical = c.dt_critical;
    r.ratio = c.ratio;
    r.body = c.body;
    r.rotational = c.rotational ? 1 : 0;
    r.unsafe = c.unsafe ? 1 : 0;
    r.warn = c.warn ? 1 : 0;
    *out = r;
  });
}

brc_status brc_world_step(brc_world* world, int64_t steps) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    if (steps < 0) fail(BRC_INVALID_ARGUMENT, "steps must be >= 0 (got " + std::to_string(steps) + ")");
    refuse_if_failed(h, "step");
    if (h->refuse_unsafe_dt && !h->dt_checked) {
      const TimeStepCheck c = check_time_step(h->world());
      if (c.unsafe) fail(BRC_STATE_ERROR, c.message);
      h->dt_checked = true;
    }
    step_or_mark_failed(h, [&] { step_recorded(h, steps); });
  });
}

}  // extern "C"
