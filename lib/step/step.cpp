// The time step as an explicit list of stages (docs/architecture.md). Each stage
// reads and writes whole arrays; every per-body sum runs in a fixed order, so the
// result is the same for any thread count (docs/determinism.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <span>
#include <stdexcept>
#include <string>
#include <tuple>

#include <omp.h>

#include "collide/broadphase.hpp"
#include "collide/narrowphase.hpp"
#include "force/bond_kernel.hpp"
#include "force/bond_law.hpp"
#include "force/contact_law.hpp"
#include "geom/polygon.hpp"
#include "state/parallel.hpp"
#include "step/contact_depth.hpp"
#include "step/wall_near.hpp"
#include "step/walls.hpp"
#include "step/world.hpp"

namespace breccia {
namespace {

using i64 = std::int64_t;

// ---- stage: bonded-pair exclusion set ---------------------------------------
bool refresh_bonded_keys(World& w) {
  auto& s = w.scratch;
  const auto broken = static_cast<std::int64_t>(w.breaks.size());
  if (s.bonds_seen == w.bonds.size() && s.broken_seen == broken) return false;
  s.bonded_keys.clear();
  for (std::size_t b = 0; b < w.bonds.size(); ++b)
    if (w.bonds.intact(b)) s.bonded_keys.push_back(pair_key(w.bonds.i[b], w.bonds.j[b]));
  std::sort(s.bonded_keys.begin(), s.bonded_keys.end());
  // Per-body bond lists (all bonds, broken ones are skipped when gathered).
  const auto n = static_cast<i64>(w.bodies.size());
  s.bond_start.assign(n + 1, 0);
  for (std::size_t b = 0; b < w.bonds.size(); ++b) {
    ++s.bond_start[w.bonds.i[b] + 1];
    ++s.bond_start[w.bonds.j[b] + 1];
  }
  for (i64 i = 0; i < n; ++i) s.bond_start[i + 1] += s.bond_start[i];
  s.bond_items.assign(s.bond_start[n], 0);
  std::vector<std::int32_t> fill(s.bond_start.begin(), s.bond_start.end() - 1);
  for (std::size_t b = 0; b < w.bonds.size(); ++b) {
    s.bond_items[fill[w.bonds.i[b]]++] = static_cast<std::int32_t>(2 * b);
    s.bond_items[fill[w.bonds.j[b]]++] = static_cast<std::int32_t>(2 * b + 1);
  }
  s.bonds_seen = w.bonds.size();
  s.broken_seen = broken;
  return true;
}

// ---- stage: the pairs the narrow phase evaluates ------------------------------
// The broad phase's candidates less the bonded pairs, redone only when either
// list changes (rare), so that no step walks the bonded list.
void refresh_live_pairs(World& w, bool changed) {
  auto& s = w.scratch;
  if (!changed && s.live_version != 0) return;
  s.live_pairs.clear();
  std::set_difference(w.broad.pairs.begin(), w.broad.pairs.end(), s.bonded_keys.begin(), s.bonded_keys.end(),
                      std::back_inserter(s.live_pairs));
  ++s.live_version;
}

// ---- stage: contact merge -----------------------------------------------------
// One merged entry, shared by the contact and the wall-contact lists: slot m of
// `nc` gets `key`, its two ids (the key's halves), the geometry of slot k of
// the narrow output, and the shear history of the same key in `old` (0 for a
// new pair). `o` walks `old` forward: keys arrive in increasing order. Returns
// whether the pair was in `old`.
inline auto ids(Contacts& c) { return std::tie(c.i, c.j); }
inline auto ids(WallContacts& c) { return std::tie(c.wall, c.body); }
// Always inlined: it is the body of the merge loop (out of line it costs ~3 %
// of a 1500-body step).
template <class List>
[[gnu::always_inline]] inline bool put_contact(List& nc, std::size_t m, std::uint64_t key, const NarrowOutput& g, i64 k, const List& old,
                 std::size_t& o) {
  while (o < old.size() && old.key[o] < key) ++o;
  const bool was = o < old.size() && old.key[o] == key;
  nc.key[m] = key;
  auto [a, b] = ids(nc);
  a[m] = static_cast<std::int32_t>(key >> 32);
  b[m] = static_cast<std::int32_t>(key & 0xffffffffu);
  nc.ft[m] = was ? old.ft[o] : 0.0;
  nc.area[m] = g.area[k];
  nc.px[m] = g.px[k];
  nc.py[m] = g.py[k];
  nc.nx[m] = g.nx[k];
  nc.ny[m] = g.ny[k];
  nc.depth[m] = g.depth[k];
  return was;
}

// New contact list = the overlapping candidates, in key order, with the shear
// history of the pairs that were already in contact.
void merge_contacts(World& w) {
  const NarrowOutput& g = w.scratch.narrow;
  const auto& pairs = w.scratch.live_pairs;
  Contacts& old = w.contacts;
  Contacts& nc = w.scratch.spare_contacts;  // (its buffers are reused: no allocation in a steady state)
  // Each thread copies a contiguous range of the candidates to its place in
  // the list (a count, a prefix, a copy): the same list for any thread count.
  const auto np = static_cast<i64>(pairs.size());
  const int nt = np > kParallelItems ? w.config.threads : 1;
  std::vector<std::size_t>& first = w.scratch.merge_first;
  first.assign(static_cast<std::size_t>(nt) + 1, 0);
  std::vector<std::uint8_t>& kept = w.scratch.merge_kept;  // per thread: every contact was there before
  kept.assign(static_cast<std::size_t>(nt), 1);
  parallel_region(nt, nt > 1, [&](int t, int tn) {
    const i64 lo = np * t / tn, hi = np * (t + 1) / tn;
    std::size_t cnt = 0;
    for (i64 k = lo; k < hi; ++k) cnt += g.hit[k];
    first[t + 1] = cnt;
#pragma omp barrier
#pragma omp single
    {
      for (int q = 0; q < tn; ++q) first[q + 1] += first[q];
      nc.resize(first[tn]);
    }
    std::size_t m = first[t];
    std::size_t o = lo < np ? static_cast<std::size_t>(std::lower_bound(old.key.begin(), old.key.end(), pairs[lo]) -
                                                       old.key.begin())
                            : old.size();
    for (i64 k = lo; k < hi; ++k) {
      if (!g.hit[k]) continue;
      if (!put_contact(nc, m, pairs[k], g, k, old, o)) kept[t] = 0;
      ++m;
    }
  });
  // The same pairs as last step (none new, none gone): the per-body lists of
  // the gather still hold.
  bool same = nc.size() == old.size() && w.scratch.body_start.size() == w.bodies.size() + 1;
  for (const auto k : kept) same = same && k != 0;
  w.scratch.contacts_same = same;
  std::swap(w.contacts, nc);
}

// Depth and depth / equivalent diameter of each contact, computed in the
// parallel contact-force loop and summed in contact order by overlap_stats.
// Per calling thread (a campaign steps several worlds at once), not state.
thread_local std::vector<double> t_depth, t_depth_rel;

// ---- stage: contact forces ----------------------------------------------------
void contact_forces(World& w) {
  Contacts& c = w.contacts;
  const Bodies& b = w.bodies;
  const double dt = w.config.dt;
  const auto n = static_cast<i64>(c.size());
  t_depth.resize(c.size());
  t_depth_rel.resize(c.size());
  w.scratch.cfx.resize(c.size());
  w.scratch.cfy.resize(c.size());
  double* cfx = w.scratch.cfx.data();
  double* cfy = w.scratch.cfy.data();
  double* depth = t_depth.data();
  double* rel = t_depth_rel.data();
  parallel_for(n, w.config.threads, kParallelItems, [&](i64 k) {
    const std::int32_t i = c.i[k], j = c.j[k];
    depth[k] = contact_depth(c, b, w.config.law, k);
    rel[k] = depth[k] / equivalent_diameter(std::min(b.area[i], b.area[j]));
    const PairMaterial pm = combine(w.materials[b.material[i]], w.materials[b.material[j]]);
    const Vec2 nrm{c.nx[k], c.ny[k]}, p{c.px[k], c.py[k]};
    const Vec2 vi = point_velocity({b.vx[i], b.vy[i]}, b.w[i], {b.x[i], b.y[i]}, p);
    const Vec2 vj = point_velocity({b.vx[j], b.vy[j]}, b.w[j], {b.x[j], b.y[j]}, p);
    const double vt = dot(vj - vi, perp(nrm));
    // The energy-conserving law stores L in depth (narrow phase) so kn * depth
    // is kn * L; see docs/model.md section 2.
    const ContactForce f = contact_force(pm.kn, pm.ks, pm.mu, c.depth[k], vt, c.ft[k], dt);
    c.fn[k] = f.fn;
    c.ft[k] = f.ft;
    const Vec2 on_j = f.fn * nrm + f.ft * perp(nrm);  // (once here, not once per body in the gather)
    cfx[k] = on_j.x;
    cfy[k] = on_j.y;
  });
}

// ---- stage: wall contacts and forces -----------------------------------------
void wall_contacts(World& w) {
  const Bodies& b = w.bodies;
  const auto n = static_cast<i64>(b.size());
  const auto nw = static_cast<i64>(w.walls.size());
  WallContacts& old = w.wall_contacts;
  WallContacts& nc = w.scratch.spare_wall_contacts;
  if (nw == 0) {
    w.wall_contacts.clear();
    return;
  }
  // Slot q n + i for (wall q, body i). Most bodies are far from every wall:
  // the slots that may touch are kept between steps (step/wall_near.hpp); of
  // those, the ones whose bounding circle reaches past the wall, in slot
  // order, get their overlap computed, and the merge walks them alone.
  NarrowOutput& s = w.scratch.wall_geom;
  const auto slots = static_cast<std::size_t>(n * nw);
  // (Sized, not cleared: only the kept slots are read.)
  s.hit.resize(slots);
  for (auto* v : {&s.area, &s.px, &s.py, &s.nx, &s.ny, &s.depth}) v->resize(slots);
  const std::span<const std::int64_t> near = near_wall_slots(w.scratch.wall_near, b, w.walls, w.broad.max_disp,
                                                             w.stats.rebuilt, 4.0 * w.broad.skin);
  std::vector<std::int64_t>& slot_list = w.scratch.wall_slots;
  slot_list.resize(near.size());
  std::size_t nkept = 0;
  for (const std::int64_t slot : near) {
    const i64 q = slot / n, i = slot - q * n;
    slot_list[nkept] = slot;
    nkept += !(wall_gap(w.walls[q], b.x[i], b.y[i]) >= b.radius[i]);  // (gap >= r: no contact)
  }
  const std::span<const std::int64_t> kept(slot_list.data(), nkept);
  for (const std::int64_t slot : kept) s.hit[slot] = 1;
  parallel_for(static_cast<i64>(kept.size()), w.config.threads, kParallelItems, [&](i64 k) {
    const i64 slot = kept[k], q = slot / n, i = slot - q * n;
    const Wall& wl = w.walls[q];
    const double d = wall_gap(wl, b.x[i], b.y[i]);
    Overlap o;
    if (!overlap_halfplane(wl.normal, wl.offset, &b.world[b.vbegin[i]], b.vcount[i], o)) {
      s.hit[slot] = 0;
      return;
    }
    const double lmin = kChordMinFraction * b.radius[i];
    const Vec2 cw = Vec2{b.x[i], b.y[i]} - (d + b.radius[i]) * wl.normal;  // a point behind the wall
    const ContactGeom g = contact_from_overlap(o, cw, {b.x[i], b.y[i]}, lmin);
    s.area[slot] = g.area;
    s.px[slot] = g.point.x;
    s.py[slot] = g.point.y;
    s.nx[slot] = g.normal.x;
    s.ny[slot] = g.normal.y;
    s.depth[slot] = g.depth;
  });
  std::size_t count = 0;
  for (const auto slot : kept) count += s.hit[slot];
  nc.resize(count);
  std::size_t m = 0, o = 0;
  for (const auto slot : kept) {
    if (!s.hit[slot]) continue;
    const i64 q = slot / n, i = slot - q * n;
    put_contact(nc, m, pair_key(static_cast<std::int32_t>(q), static_cast<std::int32_t>(i)), s, slot, old, o);
    ++m;
  }
  const double dt = w.config.dt;
  for (auto& wl : w.walls) wl.force_n = wl.force_t = 0.0;
  for (std::size_t k = 0; k < nc.size(); ++k) {
    const Wall& wl = w.walls[nc.wall[k]];
    const std::int32_t i = nc.body[k];
    const Material& mb = w.materials[b.material[i]];
    const Material& mw = w.materials[wl.material];
    const double kn = std::min(mb.kn, mw.kn), ks = std::min(mb.ks, mw.ks);
    const Vec2 nrm{nc.nx[k], nc.ny[k]}, p{nc.px[k], nc.py[k]};
    const Vec2 vb = point_velocity({b.vx[i], b.vy[i]}, b.w[i], {b.x[i], b.y[i]}, p);
    const Vec2 vw = wl.velocity * wl.normal;
    const ContactForce f = contact_force(kn, ks, wl.mu, nc.depth[k], dot(vb - vw, perp(nrm)), nc.ft[k], dt);
    nc.fn[k] = f.fn;
    nc.ft[k] = f.ft;
  }
  // Wall totals in contact order (fixed): the reaction the servo reads.
  for (std::size_t k = 0; k < nc.size(); ++k) {
    Wall& wl = w.walls[nc.wall[k]];
    wl.force_n += nc.fn[k];
    wl.force_t += nc.ft[k];
  }
  std::swap(w.wall_contacts, nc);
}

// ---- stage: bond forces and failure -------------------------------------------
void bond_forces(World& w) {
  Bonds& bd = w.bonds;
  const Bodies& b = w.bodies;
  auto& s = w.scratch;
  const auto nb = static_cast<i64>(bd.size());
  // (Sized, not cleared: the gather reads a bond's entries only while it is
  // intact, and a bond that fails here is broken before the gather.)
  for (auto* v : {&s.bfx, &s.bfy, &s.bpx, &s.bpy, &s.bm}) v->resize(nb);
  std::vector<std::uint8_t>& fail = s.bond_fail;
  fail.resize(nb);
  const BondKernelArgs args = bond_kernel_args(b, bd, w.bond_strengths.data(), fail.data(), s.bfx.data(),
                                               s.bfy.data(), s.bpx.data(), s.bpy.data(), s.bm.data());
  // (Every level gives the same bits: force/bond_kernel.hpp.)
  auto* kernel = bond_kernel_scalar;
  switch (resolve_simd(w.config.simd)) {
    case SimdLevel::avx512: kernel = bond_kernel_avx512; break;
    case SimdLevel::avx2: kernel = bond_kernel_avx2; break;
    default: break;
  }
  parallel_region(w.config.threads, nb > kParallelItems, [&](int t, int tn) {
    kernel(args, nb * t / tn, nb * (t + 1) / tn);
  });
  // Events in bond order, whatever the thread count.
  i64 broke = 0;
  for (i64 k = 0; k < nb; ++k) {
    if (!fail[k]) continue;
    const BondStress st = bond_stress(bd.fn[k], bd.fs[k], bd.moment[k], bd.length[k]);
    BreakEvent e;
    e.step = w.step;
    e.time = w.time;
    e.bond = static_cast<std::int32_t>(k);
    e.base = bd.base[k];
    e.i = bd.i[k];
    e.j = bd.j[k];
    e.mode = static_cast<BreakMode>(fail[k]);
    e.sigma_tension = st.sigma_tension;
    e.sigma_compression = st.sigma_compression;
    e.tau = st.tau;
    e.sigma_n = st.sigma_n;
    w.breaks.push_back(e);
    bd.mode[k] = fail[k];
    ++broke;
  }
  w.stats.bonds_broken_this_step = broke;
}

// The integration loop of Integrator, over raw restrict-qualified arrays and
// without a branch, so that the compiler vectorises it: the same IEEE
// operations per body (no FMA, no reassociation), two bodies at a time, which
// keeps each body's square root and division from waiting on the last one's.
void integrate_range(double* __restrict vx, double* __restrict vy, double* __restrict w, double* __restrict x,
                     double* __restrict y, double* __restrict th, double* __restrict qc, double* __restrict qs,
                     const double* __restrict fx, const double* __restrict fy, const double* __restrict tq,
                     const double* __restrict im, const double* __restrict ii, i64 lo, i64 hi, double dt,
                     double at, double bt, double ar, double br) {
  for (i64 i = lo; i < hi; ++i) {
    vx[i] = (at * vx[i] + dt * fx[i] * im[i]) * bt;
    vy[i] = (at * vy[i] + dt * fy[i] * im[i]) * bt;
    w[i] = (ar * w[i] + dt * tq[i] * ii[i]) * br;
    x[i] += dt * vx[i];
    y[i] += dt * vy[i];
    const double da = dt * w[i];
    th[i] += da;
    const double c = qc[i] - da * qs[i], sn = qs[i] + da * qc[i];
    const double inv = 1.0 / std::sqrt(c * c + sn * sn);
    qc[i] = c * inv;
    qs[i] = sn * inv;
  }
}

// Integration of bodies [lo, hi) (used by gather_and_integrate). Fixed bodies
// (inv_mass 0) keep their state: saved before the loop and put back after it
// (a select in the loop would stop the vectoriser).
struct Integrator {
  double dt, at, bt, ar, br;
  explicit Integrator(const StepConfig& c)
      : dt(c.dt),
        at(1.0 - 0.5 * c.damp_t * c.dt),
        bt(1.0 / (1.0 + 0.5 * c.damp_t * c.dt)),
        ar(1.0 - 0.5 * c.damp_r * c.dt),
        br(1.0 / (1.0 + 0.5 * c.damp_r * c.dt)) {}
  void operator()(Bodies& b, i64 lo, i64 hi) const {
    std::vector<double>* arrays[8] = {&b.vx, &b.vy, &b.w, &b.x, &b.y, &b.theta, &b.qc, &b.qs};
    static thread_local std::vector<std::pair<i64, std::array<double, 8>>> fixed;
    fixed.clear();
    for (i64 i = lo; i < hi; ++i)
      if (b.inv_mass[i] == 0.0) {
        std::array<double, 8> v;
        for (int f = 0; f < 8; ++f) v[f] = (*arrays[f])[i];
        fixed.emplace_back(i, v);
      }
    integrate_range(b.vx.data(), b.vy.data(), b.w.data(), b.x.data(), b.y.data(), b.theta.data(), b.qc.data(),
                    b.qs.data(), b.fx.data(), b.fy.data(), b.tq.data(), b.inv_mass.data(), b.inv_inertia.data(), lo,
                    hi, dt, at, bt, ar, br);
    for (const auto& [i, v] : fixed)
      for (int f = 0; f < 8; ++f) (*arrays[f])[i] = v[f];
  }
};

// ---- stages: per-body gather, then integration --------------------------------
// Leapfrog with semi-implicit mass-proportional damping (docs/model.md section 4):
// v+ = ((1 - c dt/2) v- + dt F/m) / (1 + c dt/2). The orientation advances as a
// unit complex number, renormalised with sqrt: no trigonometry in the step.
// Body i's gather reads no other body's state and its integration writes only
// body i; the integration is a second loop so that it vectorises.
void gather_and_integrate(World& w) {
  Bodies& b = w.bodies;
  const Contacts& c = w.contacts;
  auto& s = w.scratch;
  const auto n = static_cast<i64>(b.size());
  // Contact lists per body, in contact order (a counting sort is stable);
  // kept from the last step when the contact pairs are the same.
  if (!s.contacts_same) {
    s.body_start.assign(n + 1, 0);
    for (std::size_t k = 0; k < c.size(); ++k) {
      ++s.body_start[c.i[k] + 1];
      ++s.body_start[c.j[k] + 1];
    }
    for (i64 i = 0; i < n; ++i) s.body_start[i + 1] += s.body_start[i];
    s.body_items.resize(s.body_start[n]);
    s.fill.assign(s.body_start.begin(), s.body_start.end() - 1);
    for (std::size_t k = 0; k < c.size(); ++k) {
      s.body_items[s.fill[c.i[k]]++] = static_cast<std::int32_t>(2 * k);
      s.body_items[s.fill[c.j[k]]++] = static_cast<std::int32_t>(2 * k + 1);
    }
  }
  // Wall contacts are few per body; index them by body too.
  const WallContacts& wc = w.wall_contacts;
  std::vector<std::int32_t>& wstart = s.wall_start;
  std::vector<std::int32_t>& witems = s.wall_items;
  wstart.assign(n + 1, 0);
  witems.resize(wc.size());
  for (std::size_t k = 0; k < wc.size(); ++k) ++wstart[wc.body[k] + 1];
  for (i64 i = 0; i < n; ++i) wstart[i + 1] += wstart[i];
  s.fill.assign(wstart.begin(), wstart.end() - 1);
  for (std::size_t k = 0; k < wc.size(); ++k) witems[s.fill[wc.body[k]]++] = static_cast<std::int32_t>(k);
  const Vec2 g = w.config.gravity;
  const Bonds& bd = w.bonds;
  const Integrator advance(w.config);
  auto gather = [&](i64 i) {
    const Vec2 xi{b.x[i], b.y[i]};
    double fx = 0.0, fy = 0.0, tq = 0.0;
    for (std::int32_t e = s.body_start[i]; e < s.body_start[i + 1]; ++e) {
      const std::int32_t item = s.body_items[e];
      const std::int32_t k = item >> 1;
      Vec2 f{s.cfx[k], s.cfy[k]};  // on j (contact_forces)
      if ((item & 1) == 0) f = -f;
      fx += f.x;
      fy += f.y;
      tq += cross(Vec2{c.px[k], c.py[k]} - xi, f);
    }
    for (std::int32_t e = s.bond_start[i]; e < s.bond_start[i + 1]; ++e) {
      const std::int32_t item = s.bond_items[e];
      const std::int32_t k = item >> 1;
      if (!bd.intact(k)) continue;
      Vec2 f{s.bfx[k], s.bfy[k]};  // on i
      double m = s.bm[k];
      if (item & 1) {
        f = -f;
        m = -m;
      }
      fx += f.x;
      fy += f.y;
      tq += cross(Vec2{s.bpx[k], s.bpy[k]} - xi, f) + m;
    }
    for (std::int32_t e = wstart[i]; e < wstart[i + 1]; ++e) {
      const std::int32_t k = witems[e];
      const Vec2 nrm{wc.nx[k], wc.ny[k]};
      const Vec2 f = wc.fn[k] * nrm + wc.ft[k] * perp(nrm);
      fx += f.x;
      fy += f.y;
      tq += cross(Vec2{wc.px[k], wc.py[k]} - xi, f);
    }
    fx += b.ex[i] + b.mass[i] * g.x;
    fy += b.ey[i] + b.mass[i] * g.y;
    tq += b.et[i];
    b.fx[i] = fx;
    b.fy[i] = fy;
    b.tq[i] = tq;
  };
  // One region: each thread gathers its range of bodies, then integrates it
  // (no barrier between: a gather reads no other body's state).
  parallel_region(w.config.threads, n > kParallelItems, [&](int t, int tn) {
    const i64 lo = n * t / tn, hi = n * (t + 1) / tn;
    for (i64 i = lo; i < hi; ++i) gather(i);
    advance(b, lo, hi);
  });
}

// A diverging run must stop with a clear message, not feed NaN to the next
// stage (the broad phase would size its grid from it).
void check_finite(const World& w) {
  const Bodies& b = w.bodies;
  for (std::size_t i = 0; i < b.size(); ++i)
    if (!std::isfinite(b.x[i]) || !std::isfinite(b.y[i]) || !std::isfinite(b.w[i]))
      throw std::runtime_error("simulation diverged at step " + std::to_string(w.step) + ": body " +
                               std::to_string(i) + " has a non-finite position or velocity (dt too large for the "
                               "stiffness? see check_time_step)");
}

void overlap_stats(World& w) {
  const Contacts& c = w.contacts;
  double mx = 0.0, sum = 0.0, mxr = 0.0, sumr = 0.0;
  // In contact order (the sums' bits depend on it); d and d / dia from contact_forces.
  const double* depth = t_depth.data();
  const double* rel = t_depth_rel.data();
  for (std::size_t k = 0; k < c.size(); ++k) {
    const double d = depth[k];
    mx = std::max(mx, d);
    sum += d;
    mxr = std::max(mxr, rel[k]);
    sumr += rel[k];
  }
  const double nc = c.size() > 0 ? static_cast<double>(c.size()) : 1.0;
  w.stats.max_depth = mx;
  w.stats.mean_depth = sum / nc;
  w.stats.max_depth_rel = mxr;
  w.stats.mean_depth_rel = sumr / nc;
}

}  // namespace

double World::effective_skin() const {
  if (config.skin > 0.0) return config.skin;
  if (bodies.size() == 0) return 0.0;
  double r = 0.0;
  for (const double v : bodies.radius) r += v;
  return 0.2 * r / static_cast<double>(bodies.size());
}

void invalidate_caches(World& w) {
  w.broad = BroadPhase{};
  w.scratch = StepScratch{};
}

void step_world(World& w) {
  const int threads = std::max(1, w.config.threads);
  w.config.threads = threads;
  // (An invalid broad phase: the world was built, changed or loaded since the
  // last step; its arrays lose the spare capacity of their growth.)
  if (!w.broad.valid) {
    w.bodies.shrink_to_fit();
    w.bonds.shrink_to_fit();
  }
  // 1. world vertices from the orientations
  w.bodies.transform_vertices(threads);
  // 2. bonded pairs are not contacts while their bond is intact
  const bool bonds_changed = refresh_bonded_keys(w);
  // 3. broad phase (rebuilt only when the two largest displacements pass the skin)
  // (The skin from the radii is kept: a pass over every body each step
  // otherwise. Radii change only with the bodies, which resets the scratch.)
  if (w.config.skin <= 0.0 && w.scratch.auto_skin < 0.0) w.scratch.auto_skin = w.effective_skin();
  const double skin = w.config.skin > 0.0 ? w.config.skin : w.scratch.auto_skin;
  w.stats.rebuilt = update_broadphase(w.broad, w.bodies, skin, threads);
  w.stats.candidate_pairs = static_cast<i64>(w.broad.pairs.size());
  refresh_live_pairs(w, bonds_changed || w.stats.rebuilt);
  // 4. narrow phase over the candidates (scalar or SIMD, identical bits;
  // classifications reused while they provably hold)
  narrow_phase(w.bodies, w.scratch.live_pairs, w.config.law, w.config.simd, threads, w.scratch.narrow,
               w.config.reuse_classification ? &w.scratch.narrow_cache : nullptr, w.scratch.live_version);
  // 5. contact list with shear history carried over
  merge_contacts(w);
  // 6. contact forces
  contact_forces(w);
  // 7. walls: contacts, forces, reactions
  wall_contacts(w);
  // 8. bonds: forces, failure, break events
  bond_forces(w);
  // 9. per-body gather in a fixed order, 10. integration (one loop)
  gather_and_integrate(w);
  check_finite(w);
  // 11. walls: stresses, servo, motion
  update_walls(w);
  overlap_stats(w);
  ++w.step;
  w.time += w.config.dt;
}

void step_world(World& w, std::int64_t n) {
  for (std::int64_t k = 0; k < n; ++k) step_world(w);
}

}  // namespace breccia
