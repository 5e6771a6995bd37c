#include "io/state_arrays.hpp"

namespace breccia {

std::size_t ArrayView::elem_size() const {
  switch (type) {
    case ElemType::f64: return 8;
    case ElemType::i32: return 4;
    case ElemType::u8: return 1;
    case ElemType::u64: return 8;
    case ElemType::i64: return 8;
  }
  return 1;
}

namespace {
ArrayView view(std::string_view n, const std::vector<double>& v) { return {n, ElemType::f64, v.data(), v.size()}; }
ArrayView view(std::string_view n, const std::vector<std::int32_t>& v) { return {n, ElemType::i32, v.data(), v.size()}; }
ArrayView view(std::string_view n, const std::vector<std::uint8_t>& v) { return {n, ElemType::u8, v.data(), v.size()}; }
ArrayView view(std::string_view n, const std::vector<std::uint64_t>& v) { return {n, ElemType::u64, v.data(), v.size()}; }
ArrayView view(std::string_view n, const std::vector<std::int64_t>& v) { return {n, ElemType::i64, v.data(), v.size()}; }
}  // namespace

StateArrays state_arrays(const World& w) {
  StateArrays s;
  s.scalars_f64.reserve(8);
  s.scalars_i64.reserve(8);
  auto& a = s.arrays;
  // Clock, RNG and the physical part of the configuration (threads, SIMD level
  // and skin are excluded: the bits do not depend on them).
  s.scalars_i64.push_back({w.step, static_cast<std::int64_t>(w.rng.seed), static_cast<std::int64_t>(w.rng.counter),
                           static_cast<std::int64_t>(w.config.law)});
  a.push_back(view("clock.step_rng_law", s.scalars_i64.back()));
  s.scalars_f64.push_back({w.time, w.config.dt, w.config.damp_t, w.config.damp_r, w.config.gravity.x,
                           w.config.gravity.y});
  a.push_back(view("clock.time_config", s.scalars_f64.back()));
  std::vector<double> mats;
  for (const auto& m : w.materials) mats.insert(mats.end(), {m.density, m.kn, m.ks, m.mu});
  for (const auto& m : w.bond_strengths) mats.insert(mats.end(), {m.sigma_t, m.sigma_c, m.cohesion, m.mu_b});
  s.scalars_f64.push_back(std::move(mats));
  a.push_back(view("materials", s.scalars_f64.back()));

  const Bodies& b = w.bodies;
  a.push_back(view("bodies.x", b.x));
  a.push_back(view("bodies.y", b.y));
  a.push_back(view("bodies.qc", b.qc));
  a.push_back(view("bodies.qs", b.qs));
  a.push_back(view("bodies.theta", b.theta));
  a.push_back(view("bodies.vx", b.vx));
  a.push_back(view("bodies.vy", b.vy));
  a.push_back(view("bodies.w", b.w));
  a.push_back(view("bodies.fx", b.fx));
  a.push_back(view("bodies.fy", b.fy));
  a.push_back(view("bodies.tq", b.tq));
  a.push_back(view("bodies.ex", b.ex));
  a.push_back(view("bodies.ey", b.ey));
  a.push_back(view("bodies.et", b.et));
  a.push_back(view("bodies.mass", b.mass));
  a.push_back(view("bodies.inertia", b.inertia));
  a.push_back(view("bodies.area", b.area));
  // Stored, not derived on load: a fixed body has inv_mass 0 with mass > 0.
  a.push_back(view("bodies.inv_mass", b.inv_mass));
  a.push_back(view("bodies.inv_inertia", b.inv_inertia));
  a.push_back(view("bodies.radius", b.radius));
  a.push_back(view("bodies.material", b.material));
  a.push_back(view("bodies.base", b.base));
  a.push_back(view("bodies.vbegin", b.vbegin));
  a.push_back(view("bodies.vcount", b.vcount));
  a.push_back({"bodies.local", ElemType::f64, b.local.data(), 2 * b.local.size()});

  const Bonds& d = w.bonds;
  a.push_back(view("bonds.i", d.i));
  a.push_back(view("bonds.j", d.j));
  a.push_back(view("bonds.base", d.base));
  a.push_back(view("bonds.aix", d.aix));
  a.push_back(view("bonds.aiy", d.aiy));
  a.push_back(view("bonds.ajx", d.ajx));
  a.push_back(view("bonds.ajy", d.ajy));
  a.push_back(view("bonds.nix", d.nix));
  a.push_back(view("bonds.niy", d.niy));
  a.push_back(view("bonds.njx", d.njx));
  a.push_back(view("bonds.njy", d.njy));
  a.push_back(view("bonds.length", d.length));
  a.push_back(view("bonds.kn", d.kn));
  a.push_back(view("bonds.ks", d.ks));
  a.push_back(view("bonds.kr", d.kr));
  a.push_back(view("bonds.theta0", d.theta0));
  a.push_back(view("bonds.strength", d.strength));
  a.push_back(view("bonds.mode", d.mode));
  a.push_back(view("bonds.fn", d.fn));
  a.push_back(view("bonds.fs", d.fs));
  a.push_back(view("bonds.moment", d.moment));

  const Contacts& c = w.contacts;
  a.push_back(view("contacts.key", c.key));
  a.push_back(view("contacts.ft", c.ft));
  a.push_back(view("contacts.fn", c.fn));
  a.push_back(view("contacts.nx", c.nx));
  a.push_back(view("contacts.ny", c.ny));
  a.push_back(view("contacts.px", c.px));
  a.push_back(view("contacts.py", c.py));
  a.push_back(view("contacts.depth", c.depth));
  a.push_back(view("contacts.area", c.area));

  const WallContacts& wc = w.wall_contacts;
  a.push_back(view("wall_contacts.key", wc.key));
  a.push_back(view("wall_contacts.ft", wc.ft));
  a.push_back(view("wall_contacts.fn", wc.fn));
  a.push_back(view("wall_contacts.nx", wc.nx));
  a.push_back(view("wall_contacts.ny", wc.ny));
  a.push_back(view("wall_contacts.px", wc.px));
  a.push_back(view("wall_contacts.py", wc.py));
  a.push_back(view("wall_contacts.depth", wc.depth));
  a.push_back(view("wall_contacts.area", wc.area));

  std::vector<double> walls;
  for (const auto& q : w.walls)
    walls.insert(walls.end(), {q.normal.x, q.normal.y, q.offset, q.velocity, static_cast<double>(q.mode),
                               q.target_stress, q.servo_alpha, q.max_speed, static_cast<double>(q.material), q.mu,
                               static_cast<double>(q.span_a), static_cast<double>(q.span_b), q.length,
                               q.force_n, q.force_t, static_cast<double>(q.contacts), q.stress});
  // Hashed when set, so that runs without integral action keep the hashes
  // they had before the field existed.
  for (const auto& q : w.walls)
    if (q.servo_integral != 0.0) walls.push_back(q.servo_integral);
  s.scalars_f64.push_back(std::move(walls));
  a.push_back(view("walls", s.scalars_f64.back()));

  std::vector<std::int64_t> ev;
  std::vector<double> evf;
  for (const auto& e : w.breaks) {
    ev.insert(ev.end(), {e.step, e.bond, e.base, e.i, e.j, static_cast<std::int64_t>(e.mode)});
    evf.insert(evf.end(), {e.time, e.sigma_tension, e.sigma_compression, e.tau, e.sigma_n});
  }
  s.scalars_i64.push_back(std::move(ev));
  a.push_back(view("breaks.ids", s.scalars_i64.back()));
  s.scalars_f64.push_back(std::move(evf));
  a.push_back(view("breaks.stresses", s.scalars_f64.back()));
  return s;
}

}  // namespace breccia
