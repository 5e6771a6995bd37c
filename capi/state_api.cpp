// C API: reading the state (counts, bodies, vertices, contacts, bonds, breaks,
// walls, fragments, hash) and writing positions and velocities.
#include <cstring>
#include <utility>
#include <vector>

#include "internal.hpp"
#include "geom/trig.hpp"
#include "format/state_hash.hpp"
#include "measure/fragments.hpp"
#include "step/contact_depth.hpp"
#include "step/walls.hpp"

using namespace breccia;
using namespace breccia::capi;

namespace {

template <class T>
void copy_out(T* dst, const std::vector<T>& src) {
  if (dst && !src.empty()) std::memcpy(dst, src.data(), src.size() * sizeof(T));
}

template <class... P>
bool any(P*... p) {
  return ((p != nullptr) || ...);
}

/// Checks a [first, first + count) range of bodies and the finiteness of the
/// given arrays before anything is written.
void range_ok(const World& w, std::int32_t first, std::int32_t count) {
  if (count < 0) fail(BRC_INVALID_ARGUMENT, "count must be >= 0 (got " + std::to_string(count) + ")");
  const auto n = static_cast<std::int64_t>(w.bodies.size());
  if (first < 0 || static_cast<std::int64_t>(first) + count > n)
    fail(BRC_OUT_OF_RANGE, "bodies [" + std::to_string(first) + ", " + std::to_string(std::int64_t{first} + count) +
                               ") are not within [0, " + std::to_string(n) + ")");
}
void all_finite(const double* a, std::int32_t count, const char* name) {
  if (!a) return;
  for (std::int32_t k = 0; k < count; ++k)
    if (!std::isfinite(a[k]))
      fail(BRC_INVALID_ARGUMENT, std::string(name) + "[" + std::to_string(k) + "] is not finite (" + num(a[k]) + ")");
}

}  // namespace

extern "C" {

brc_status brc_world_get_counts(const brc_world* world, brc_counts* out) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    need(out, "out");
    const World& w = h->world();
    brc_counts c;
    std::memset(&c, 0, sizeof c);
    c.step = w.step;
    c.time = w.time;
    c.bodies = static_cast<std::int32_t>(w.bodies.size());
    c.vertices = static_cast<std::int32_t>(w.bodies.vertex_count());
    for (std::size_t i = 0; i < w.bodies.size(); ++i)
      if (w.bodies.base[i] == static_cast<std::int32_t>(i)) ++c.base_particles;
    c.bonds = static_cast<std::int32_t>(w.bonds.size());
    for (std::size_t b = 0; b < w.bonds.size(); ++b) c.bonds_intact += w.bonds.intact(b) ? 1 : 0;
    c.contacts = static_cast<std::int32_t>(w.contacts.size());
    c.wall_contacts = static_cast<std::int32_t>(w.wall_contacts.size());
    c.walls = static_cast<std::int32_t>(w.walls.size());
    c.break_events = static_cast<std::int32_t>(w.breaks.size());
    c.materials = static_cast<std::int32_t>(w.materials.size());
    c.bond_strengths = static_cast<std::int32_t>(w.bond_strengths.size());
    *out = c;
  });
}

brc_status brc_world_get_step_stats(const brc_world* world, brc_step_stats* out) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    need(out, "out");
    const StepStats& s = h->world().stats;
    brc_step_stats r;
    std::memset(&r, 0, sizeof r);
    r.candidate_pairs = s.candidate_pairs;
    r.bonds_broken = s.bonds_broken_this_step;
    r.max_depth = s.max_depth;
    r.mean_depth = s.mean_depth;
    r.max_depth_rel = s.max_depth_rel;
    r.mean_depth_rel = s.mean_depth_rel;
    r.rebuilt = s.rebuilt ? 1 : 0;
    *out = r;
  });
}

brc_status brc_world_get_bodies(const brc_world* world, int32_t capacity, double* x, double* y, double* angle,
                                double* vx, double* vy, double* omega, double* fx, double* fy, double* torque,
                                int32_t* count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    const Bodies& b = h->world().bodies;
    if (!sized(static_cast<std::int64_t>(b.size()), capacity, any(x, y, angle, vx, vy, omega, fx, fy, torque), count,
               "bodies"))
      return;
    copy_out(x, b.x);
    copy_out(y, b.y);
    copy_out(angle, b.theta);
    copy_out(vx, b.vx);
    copy_out(vy, b.vy);
    copy_out(omega, b.w);
    copy_out(fx, b.fx);
    copy_out(fy, b.fy);
    copy_out(torque, b.tq);
  });
}

brc_status brc_world_get_body_properties(const brc_world* world, int32_t capacity, double* mass, double* inertia,
                                         double* area, double* radius, int32_t* material, int32_t* base,
                                         int32_t* count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    const Bodies& b = h->world().bodies;
    if (!sized(static_cast<std::int64_t>(b.size()), capacity, any(mass, inertia, area, radius, material, base), count,
               "bodies"))
      return;
    copy_out(mass, b.mass);
    copy_out(inertia, b.inertia);
    copy_out(area, b.area);
    copy_out(radius, b.radius);
    copy_out(material, b.material);
    copy_out(base, b.base);
  });
}

brc_status brc_world_get_vertex_offsets(const brc_world* world, int32_t capacity, int32_t* offsets, int32_t* count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    const Bodies& b = h->world().bodies;
    if (!sized(static_cast<std::int64_t>(b.size()) + 1, capacity, offsets != nullptr, count, "vertex offsets")) return;
    for (std::size_t i = 0; i < b.size(); ++i) offsets[i] = b.vbegin[i];
    offsets[b.size()] = static_cast<std::int32_t>(b.vertex_count());
  });
}

brc_status brc_world_get_vertices(const brc_world* world, int32_t capacity, double* xy, int32_t* count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    const Bodies& b = h->world().bodies;
    if (!sized(static_cast<std::int64_t>(b.vertex_count()), capacity, xy != nullptr, count, "vertices")) return;
    // From the current pose, not the step's vertex cache (refreshed only at the
    // start of each step).
    for (std::size_t i = 0; i < b.size(); ++i) {
      const Rot q{b.qc[i], b.qs[i]};
      const Vec2 c{b.x[i], b.y[i]};
      for (std::int32_t k = b.vbegin[i]; k < b.vbegin[i] + b.vcount[i]; ++k) {
        const Vec2 p = c + rotate(q, b.local[static_cast<std::size_t>(k)]);
        xy[2 * k] = p.x;
        xy[2 * k + 1] = p.y;
      }
    }
  });
}

brc_status brc_world_get_contacts(const brc_world* world, int32_t capacity, int32_t* i, int32_t* j, double* fn,
                                  double* ft, double* nx, double* ny, double* px, double* py, double* depth,
                                  double* area, int32_t* count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    const Contacts& c = h->world().contacts;
    if (!sized(static_cast<std::int64_t>(c.size()), capacity, any(i, j, fn, ft, nx, ny, px, py, depth, area), count,
               "contacts"))
      return;
    copy_out(i, c.i);
    copy_out(j, c.j);
    copy_out(fn, c.fn);
    copy_out(ft, c.ft);
    copy_out(nx, c.nx);
    copy_out(ny, c.ny);
    copy_out(px, c.px);
    copy_out(py, c.py);
    if (depth) {
      const World& w = h->world();
      for (std::size_t k = 0; k < c.size(); ++k) depth[k] = contact_depth(c, w.bodies, w.config.law, k);
    }
    copy_out(area, c.area);
  });
}

brc_status brc_world_get_wall_contacts(const brc_world* world, int32_t capacity, int32_t* wall, int32_t* body,
                                       double* fn, double* ft, double* nx, double* ny, double* px, double* py,
                                       double* depth, double* area, int32_t* count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    const WallContacts& c = h->world().wall_contacts;
    if (!sized(static_cast<std::int64_t>(c.size()), capacity, any(wall, body, fn, ft, nx, ny, px, py, depth, area),
               count, "wall contacts"))
      return;
    copy_out(wall, c.wall);
    copy_out(body, c.body);
    copy_out(fn, c.fn);
    copy_out(ft, c.ft);
    copy_out(nx, c.nx);
    copy_out(ny, c.ny);
    copy_out(px, c.px);
    copy_out(py, c.py);
    copy_out(depth, c.depth);
    copy_out(area, c.area);
  });
}

brc_status brc_world_get_bonds(const brc_world* world, int32_t capacity, int32_t* i, int32_t* j, int32_t* base,
                               int32_t* mode, double* fn, double* fs, double* moment, double* length, int32_t* count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    const Bonds& d = h->world().bonds;
    if (!sized(static_cast<std::int64_t>(d.size()), capacity, any(i, j, base, mode, fn, fs, moment, length), count,
               "bonds"))
      return;
    copy_out(i, d.i);
    copy_out(j, d.j);
    copy_out(base, d.base);
    if (mode)
      for (std::size_t k = 0; k < d.size(); ++k) mode[k] = d.mode[k];
    copy_out(fn, d.fn);
    copy_out(fs, d.fs);
    copy_out(moment, d.moment);
    copy_out(length, d.length);
  });
}

brc_status brc_world_get_break_events(const brc_world* world, int32_t first, int32_t capacity,
                                      brc_break_event* events, int32_t* count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    const auto& e = h->world().breaks;
    const auto total = static_cast<std::int64_t>(e.size());
    if (first < 0 || first > total)
      fail(BRC_OUT_OF_RANGE, "first " + std::to_string(first) + " out of range [0, " + std::to_string(total) + "]");
    if (!sized(total - first, capacity, events != nullptr, count, "break events")) return;
    for (std::int64_t k = first; k < total; ++k) {
      const BreakEvent& s = e[static_cast<std::size_t>(k)];
      brc_break_event r;
      std::memset(&r, 0, sizeof r);
      r.step = s.step;
      r.time = s.time;
      r.bond = s.bond;
      r.base = s.base;
      r.i = s.i;
      r.j = s.j;
      r.mode = static_cast<std::int32_t>(s.mode);
      r.sigma_tension = s.sigma_tension;
      r.sigma_compression = s.sigma_compression;
      r.tau = s.tau;
      r.sigma_n = s.sigma_n;
      events[k - first] = r;
    }
  });
}

brc_status brc_world_get_walls(const brc_world* world, int32_t capacity, brc_wall_state* walls, int32_t* count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    const World& w = h->world();
    if (!sized(static_cast<std::int64_t>(w.walls.size()), capacity, walls != nullptr, count, "walls")) return;
    for (std::size_t k = 0; k < w.walls.size(); ++k) {
      const Wall& q = w.walls[k];
      brc_wall_state r;
      std::memset(&r, 0, sizeof r);
      r.normal_x = q.normal.x;
      r.normal_y = q.normal.y;
      r.offset = q.offset;
      r.velocity = q.velocity;
      r.target_stress = q.target_stress;
      r.servo_alpha = q.servo_alpha;
      r.max_speed = q.max_speed;
      r.mu = q.mu;
      r.length = wall_length(w, k);
      r.force_n = q.force_n;
      r.force_t = q.force_t;
      r.stress = q.stress;
      r.mode = static_cast<std::int32_t>(q.mode);
      r.material = q.material;
      r.contacts = q.contacts;
      walls[k] = r;
    }
  });
}

brc_status brc_world_get_fragments(const brc_world* world, int32_t capacity, int32_t* label, int32_t* count,
                                   int32_t* fragment_count) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    const World& w = h->world();
    const bool fill = sized(static_cast<std::int64_t>(w.bodies.size()), capacity, label != nullptr, count, "bodies");
    if (!fill && !fragment_count) return;
    std::vector<std::pair<int, int>> intact;
    for (std::size_t b = 0; b < w.bonds.size(); ++b)
      if (w.bonds.intact(b)) intact.emplace_back(w.bonds.i[b], w.bonds.j[b]);
    const Fragments fr = find_fragments(static_cast<int>(w.bodies.size()), intact);
    if (fill)
      for (std::size_t i = 0; i < fr.label.size(); ++i) label[i] = fr.label[i];
    if (fragment_count) *fragment_count = fr.count;
  });
}

brc_status brc_world_state_hash(const brc_world* world, uint64_t* out_hash) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    need(out_hash, "out_hash");
    *out_hash = state_hash(h->world());
  });
}

brc_status brc_world_state_hash_hex(const brc_world* world, char* buffer, int32_t capacity) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    need(buffer, "buffer");
    capacity_ok(capacity);
    if (capacity < 17)
      fail(BRC_BUFFER_TOO_SMALL, "capacity " + std::to_string(capacity) + " < 17 (16 hex digits and a NUL)");
    const std::string s = hash_hex(state_hash(h->world()));
    std::memcpy(buffer, s.c_str(), 17);
  });
}

brc_status brc_world_set_positions(brc_world* world, int32_t first, int32_t count, const double* x, const double* y,
                                   const double* angle) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    range_ok(h->world(), first, count);
    all_finite(x, count, "x");
    all_finite(y, count, "y");
    all_finite(angle, count, "angle");
    Bodies& b = h->world().bodies;
    for (std::int32_t k = 0; k < count; ++k) {
      const auto i = static_cast<std::size_t>(first + k);
      if (x) b.x[i] = x[k];
      if (y) b.y[i] = y[k];
      if (angle) {
        // Deterministic trig (geom/trig.hpp): the same bits with any libm.
        b.theta[i] = angle[k];
        b.qc[i] = det_cos(angle[k]);
        b.qs[i] = det_sin(angle[k]);
      }
    }
    if (count > 0) invalidate_caches(h->world());  // the broad phase must see the jump
    journal(h, Call(api).i32(first).i32(count).array(x, count).array(y, count).array(angle, count), false);
  });
}

brc_status brc_world_set_velocities(brc_world* world, int32_t first, int32_t count, const double* vx,
                                    const double* vy, const double* omega) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    range_ok(h->world(), first, count);
    all_finite(vx, count, "vx");
    all_finite(vy, count, "vy");
    all_finite(omega, count, "omega");
    Bodies& b = h->world().bodies;
    for (std::int32_t k = 0; k < count; ++k) {
      const auto i = static_cast<std::size_t>(first + k);
      if (vx) b.vx[i] = vx[k];
      if (vy) b.vy[i] = vy[k];
      if (omega) b.w[i] = omega[k];
    }
    journal(h, Call(api).i32(first).i32(count).array(vx, count).array(vy, count).array(omega, count), false);
  });
}

}  // extern "C"
