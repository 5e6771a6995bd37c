// cereal save/load functions for every struct of the state (the checkpoint
// payload, docs/file-formats.md). Loading is bounded: every count read from the
// image is checked against the bytes that remain before anything is allocated,
// so a corrupt or hostile image cannot make the reader allocate more than a
// small multiple of its own size.
//
// The order of fields here IS the payload layout of the checkpoint format
// version in format/checkpoint.hpp: changing it means bumping that version.
#pragma once
#include <cstdint>
#include <istream>
#include <streambuf>
#include <string>
#include <type_traits>
#include <vector>

#include <cereal/archives/portable_binary.hpp>
#include <cereal/cereal.hpp>

#include "step/world.hpp"

namespace breccia {

// A new field of Wall, BreakEvent, StepConfig or the materials must be added
// below (and the format version bumped); these asserts make a forgotten one a
// compile error.
static_assert(sizeof(Vec2) == 16);
// The SoA structs are declared from their field lists (state/fields.hpp),
// which the save and load below iterate; a member declared outside the list
// fails here. (Bodies::world is the one cache outside it.)
#define BRECCIA_COUNT_FIELD(T, name, hash, doc) +1
static_assert(sizeof(Bodies) == (1 BRECCIA_BODIES_FIELDS(BRECCIA_COUNT_FIELD) BRECCIA_BODY_VERTEX_FIELDS(BRECCIA_COUNT_FIELD)) *
                                    sizeof(std::vector<double>),
              "Bodies has a member outside its field list");
static_assert(sizeof(Bonds) == (0 BRECCIA_BONDS_FIELDS(BRECCIA_COUNT_FIELD)) * sizeof(std::vector<double>),
              "Bonds has a member outside its field list");
static_assert(sizeof(Contacts) == (0 BRECCIA_CONTACTS_FIELDS(BRECCIA_COUNT_FIELD)) * sizeof(std::vector<double>),
              "Contacts has a member outside its field list");
static_assert(sizeof(WallContacts) ==
                  (0 BRECCIA_WALL_CONTACTS_FIELDS(BRECCIA_COUNT_FIELD)) * sizeof(std::vector<double>),
              "WallContacts has a member outside its field list");
#undef BRECCIA_COUNT_FIELD
static_assert(sizeof(Wall) == 136, "Wall changed: update format/serialize.hpp");
static_assert(sizeof(BreakEvent) == 72, "BreakEvent changed: update format/serialize.hpp");
static_assert(sizeof(Material) == 32 && sizeof(BondStrength) == 32, "materials changed: update format/serialize.hpp");
static_assert(sizeof(Rng) == 16, "Rng changed: update format/serialize.hpp");
static_assert(sizeof(StepConfig) == 72, "StepConfig changed: update format/serialize.hpp");

/// An input stream buffer over a byte range (no copy) that knows how much is left.
class MemInBuf : public std::streambuf {
 public:
  MemInBuf(const char* begin, const char* end) {
    char* b = const_cast<char*>(begin);  // the get area is only read
    setg(b, b, const_cast<char*>(end));
  }
  std::size_t remaining() const { return static_cast<std::size_t>(egptr() - gptr()); }
  std::size_t position() const { return static_cast<std::size_t>(gptr() - eback()); }
};

/// An output stream buffer appending to a byte vector.
class VecOutBuf : public std::streambuf {
 public:
  std::vector<std::uint8_t> data;

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    data.insert(data.end(), reinterpret_cast<const std::uint8_t*>(s), reinterpret_cast<const std::uint8_t*>(s) + n);
    return n;
  }
  int_type overflow(int_type c) override {
    if (!traits_type::eq_int_type(c, traits_type::eof())) data.push_back(static_cast<std::uint8_t>(c));
    return traits_type::not_eof(c);
  }
};

/// The input archive of a checkpoint: a portable binary archive that also knows
/// its buffer, to bound every count by the bytes that are left.
class CheckpointInput : public cereal::PortableBinaryInputArchive {
 public:
  CheckpointInput(std::istream& is, const MemInBuf& buf) : cereal::PortableBinaryInputArchive(is), buf_(&buf) {}
  std::size_t remaining() const { return buf_->remaining(); }

 private:
  const MemInBuf* buf_;
};

namespace ser {

// cereal hands nested load functions the base archive type; the object is a
// CheckpointInput (the only input archive these loaders are used with).
template <class A>
std::size_t remaining(A& ar) {
  return dynamic_cast<const CheckpointInput&>(ar).remaining();
}

template <class A>
std::uint64_t load_count(A& ar, std::size_t min_bytes_each, const char* what) {
  cereal::size_type n = 0;
  ar(cereal::make_size_tag(n));
  const std::size_t left = remaining(ar);
  if (n > left / min_bytes_each)
    throw cereal::Exception(std::string(what) + ": count " + std::to_string(n) + " needs more than the " +
                            std::to_string(left) + " bytes left in the image");
  return n;
}

/// Arrays of numbers: a count, then the elements (byte-swapped per element by
/// the portable archive on a big-endian host).
template <class A, class T>
void save_vec(A& ar, const std::vector<T>& v) {
  static_assert(std::is_arithmetic_v<T>);
  ar(cereal::make_size_tag(static_cast<cereal::size_type>(v.size())));
  if (!v.empty()) ar(cereal::binary_data(v.data(), v.size() * sizeof(T)));
}
template <class A, class T>
void load_vec(A& ar, std::vector<T>& v, const char* what) {
  static_assert(std::is_arithmetic_v<T>);
  const auto n = load_count(ar, sizeof(T), what);
  v.resize(n);
  if (n) ar(cereal::binary_data(v.data(), n * sizeof(T)));
}
template <class A>
void save_vec(A& ar, const std::vector<Vec2>& v) {
  ar(cereal::make_size_tag(static_cast<cereal::size_type>(v.size())));
  if (!v.empty()) ar(cereal::binary_data(reinterpret_cast<const double*>(v.data()), v.size() * sizeof(Vec2)));
}
template <class A>
void load_vec(A& ar, std::vector<Vec2>& v, const char* what) {
  const auto n = load_count(ar, sizeof(Vec2), what);
  v.resize(n);
  if (n) ar(cereal::binary_data(reinterpret_cast<double*>(v.data()), n * sizeof(Vec2)));
}

/// Lists of structs: min_bytes is a lower bound of one element's image.
template <class A, class T>
void save_list(A& ar, const std::vector<T>& v) {
  ar(cereal::make_size_tag(static_cast<cereal::size_type>(v.size())));
  for (const T& e : v) ar(e);
}
template <class A, class T>
void load_list(A& ar, std::vector<T>& v, std::size_t min_bytes, const char* what) {
  const auto n = load_count(ar, min_bytes, what);
  v.resize(n);
  for (T& e : v) ar(e);
}

template <class A, class E>
void save_enum(A& ar, E e) {
  ar(static_cast<std::uint8_t>(e));
}
template <class A, class E>
void load_enum(A& ar, E& e) {
  std::uint8_t u = 0;
  ar(u);
  e = static_cast<E>(u);  // range checked by validate_world
}

/// An enum as one byte, in either direction.
template <class A, class E>
void enum_u8(A& ar, E& e) {
  if constexpr (A::is_loading::value)
    load_enum(ar, e);
  else
    save_enum(ar, e);
}

}  // namespace ser

template <class A>
void serialize(A& ar, Vec2& v) {
  ar(v.x, v.y);
}
template <class A>
void serialize(A& ar, Material& m) {
  ar(m.density, m.kn, m.ks, m.mu);
}
template <class A>
void serialize(A& ar, BondStrength& s) {
  ar(s.sigma_t, s.sigma_c, s.cohesion, s.mu_b);
}
template <class A>
void serialize(A& ar, Rng& r) {
  ar(r.seed, r.counter);
}

template <class A>
void save(A& ar, const StepConfig& c) {
  ar(c.dt, c.damp_t, c.damp_r, c.gravity, c.skin, c.dt_safety);
  ser::save_enum(ar, c.law);
  ar(static_cast<std::int32_t>(c.threads));
  ser::save_enum(ar, c.simd);
}
template <class A>
void load(A& ar, StepConfig& c) {
  ar(c.dt, c.damp_t, c.damp_r, c.gravity, c.skin, c.dt_safety);
  ser::load_enum(ar, c.law);
  std::int32_t t = 1;
  ar(t);
  c.threads = t;
  ser::load_enum(ar, c.simd);
}

// One list for saving and loading each (cereal calls serialize for both).
template <class A>
void serialize(A& ar, Wall& q) {
  ar(q.normal, q.offset, q.velocity);
  ser::enum_u8(ar, q.mode);
  ar(q.target_stress, q.servo_alpha, q.max_speed, q.span_a, q.span_b, q.length, q.material, q.mu, q.force_n,
     q.force_t, q.contacts, q.stress);
}
template <class A>
void serialize(A& ar, BreakEvent& e) {
  ar(e.step, e.time, e.bond, e.base, e.i, e.j);
  ser::enum_u8(ar, e.mode);
  ar(e.sigma_tension, e.sigma_compression, e.tau, e.sigma_n);
}

// The SoA structs: every field of the struct's list, in the list's order
// (state/fields.hpp); Bodies' per-vertex arrays after its per-body ones.
#define BRECCIA_SAVE_ARRAY(T, f, hash, doc) ser::save_vec(ar, s.f);
#define BRECCIA_LOAD_ARRAY(T, f, hash, doc) ser::load_vec(ar, s.f, #f);
#define BRECCIA_SOA_IO(Type, LIST)      \
  template <class A>                    \
  void save(A& ar, const Type& s) {     \
    LIST(BRECCIA_SAVE_ARRAY)            \
  }                                     \
  template <class A>                    \
  void load(A& ar, Type& s) {           \
    LIST(BRECCIA_LOAD_ARRAY)            \
  }
#define BRECCIA_BODIES_ALL(X) BRECCIA_BODIES_FIELDS(X) BRECCIA_BODY_VERTEX_FIELDS(X)
BRECCIA_SOA_IO(Bodies, BRECCIA_BODIES_ALL)
BRECCIA_SOA_IO(Bonds, BRECCIA_BONDS_FIELDS)
BRECCIA_SOA_IO(Contacts, BRECCIA_CONTACTS_FIELDS)
BRECCIA_SOA_IO(WallContacts, BRECCIA_WALL_CONTACTS_FIELDS)
#undef BRECCIA_BODIES_ALL
#undef BRECCIA_SOA_IO
#undef BRECCIA_LOAD_ARRAY
#undef BRECCIA_SAVE_ARRAY

/// The state of a World: every field except the derived caches (broad, scratch,
/// stats), which invalidate_caches() resets after loading.
template <class A>
void save(A& ar, const World& w) {
  ar(w.config);
  ser::save_list(ar, w.materials);
  ser::save_list(ar, w.bond_strengths);
  ar(w.bodies, w.bonds, w.contacts, w.wall_contacts);
  ser::save_list(ar, w.walls);
  ser::save_list(ar, w.breaks);
  ar(w.rng, w.step, w.time);
}
template <class A>
void load(A& ar, World& w) {
  ar(w.config);
  ser::load_list(ar, w.materials, 32, "materials");
  ser::load_list(ar, w.bond_strengths, 32, "bond_strengths");
  ar(w.bodies, w.bonds, w.contacts, w.wall_contacts);
  ser::load_list(ar, w.walls, 64, "walls");
  ser::load_list(ar, w.breaks, 64, "breaks");
  ar(w.rng, w.step, w.time);
}

}  // namespace breccia
