#include "format/state_arrays.hpp"

#include <algorithm>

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
ArrayView view(std::string_view n, const std::vector<Vec2>& v) { return {n, ElemType::f64, v.data(), 2 * v.size()}; }

#define BRECCIA_HASH_SLOT(T, name, hash, doc) hash,
#define BRECCIA_CHECK_SLOTS(LIST, what)                                          \
  constexpr int what##_slots[] = {LIST(BRECCIA_HASH_SLOT)};                      \
  static_assert(hash_slots_are_a_permutation(what##_slots), #LIST ": hash slots must be 0..k-1, each once");
#define BRECCIA_BODIES_ALL(X) BRECCIA_BODIES_FIELDS(X) BRECCIA_BODY_VERTEX_FIELDS(X)
BRECCIA_CHECK_SLOTS(BRECCIA_BODIES_ALL, bodies)
BRECCIA_CHECK_SLOTS(BRECCIA_BONDS_FIELDS, bonds)
BRECCIA_CHECK_SLOTS(BRECCIA_CONTACTS_FIELDS, contacts)
BRECCIA_CHECK_SLOTS(BRECCIA_WALL_CONTACTS_FIELDS, wall_contacts)

// One field's view with its hash slot; the names are literals ("bodies.x").
struct Slotted {
  int slot;
  ArrayView view;
};
#define BRECCIA_SLOTTED_VIEW(T, name, hash, doc) \
  if ((hash) >= 0) v.push_back({(hash), view(BRECCIA_PREFIX #name, s.name)});
#define BRECCIA_FIELD_VIEWS(Type, LIST)           \
  std::vector<Slotted> field_views(const Type& s) { \
    std::vector<Slotted> v;                         \
    LIST(BRECCIA_SLOTTED_VIEW)                      \
    return v;                                       \
  }
#define BRECCIA_PREFIX "bodies."
BRECCIA_FIELD_VIEWS(Bodies, BRECCIA_BODIES_ALL)
#undef BRECCIA_PREFIX
#define BRECCIA_PREFIX "bonds."
BRECCIA_FIELD_VIEWS(Bonds, BRECCIA_BONDS_FIELDS)
#undef BRECCIA_PREFIX
#define BRECCIA_PREFIX "contacts."
BRECCIA_FIELD_VIEWS(Contacts, BRECCIA_CONTACTS_FIELDS)
#undef BRECCIA_PREFIX
#define BRECCIA_PREFIX "wall_contacts."
BRECCIA_FIELD_VIEWS(WallContacts, BRECCIA_WALL_CONTACTS_FIELDS)
#undef BRECCIA_PREFIX

template <class S>
void append_fields(std::vector<ArrayView>& out, const S& s) {
  std::vector<Slotted> v = field_views(s);
  std::sort(v.begin(), v.end(), [](const Slotted& a, const Slotted& b) { return a.slot < b.slot; });
  for (const Slotted& e : v) out.push_back(e.view);
}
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

  // The SoA structs from their field lists (state/fields.hpp), each in its
  // hash-slot order; ids that are halves of the key are not hashed.
  append_fields(a, w.bodies);
  append_fields(a, w.bonds);
  append_fields(a, w.contacts);
  append_fields(a, w.wall_contacts);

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
