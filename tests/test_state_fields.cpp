// The field lists of the structure-of-arrays structs (state/fields.hpp) drive
// the state hash and the checkpoint: changing one element of any listed field
// changes the checkpoint's payload, and changes the state hash unless the field
// is one of the key's halves (then validation refuses the inconsistent world,
// so a checkpoint cannot carry it).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "format/checkpoint.hpp"
#include "format/serialize.hpp"
#include "format/state_hash.hpp"
#include "scene.hpp"

using namespace breccia;

namespace {

// A pile that has settled onto its walls, with one bond added: every list
// holds at least one entry.
World full_world() {
  World w = test::pile(12, 3);
  for (int k = 0; k < 400 && (w.contacts.size() == 0 || w.wall_contacts.size() == 0); ++k) step_world(w, 50);
  const auto st = add_bond_strength(w, BondStrength{});
  add_bond(w, 0, 1, {0.1, 0.0}, {0.1, 0.1}, 1e7, 1e7, st);
  return w;
}

std::vector<std::uint8_t> payload(const World& w) {
  VecOutBuf buf;
  {
    std::ostream os(&buf);
    cereal::PortableBinaryOutputArchive ar(os);
    ar(w);
  }
  return buf.data;
}

// One element changed by the smallest step its type has.
void nudge(std::vector<double>& v) { v[0] = std::nextafter(v[0], 1e300); }
void nudge(std::vector<Vec2>& v) { v[0].x = std::nextafter(v[0].x, 1e300); }
template <class T>
void nudge(std::vector<T>& v) {
  v[0] = static_cast<T>(v[0] ^ T{1});
}

struct Probe {
  const World& ref;
  std::uint64_t ref_hash;
  std::vector<std::uint8_t> ref_bytes;
  int fields = 0;

  template <class T>
  void check(const World& w, std::vector<T>& field, const std::string& name, int slot) {
    ++fields;
    REQUIRE_MESSAGE(!field.empty(), name << " is empty in the test scene");
    nudge(field);
    CHECK_MESSAGE(payload(w) != ref_bytes, name << " is not in the checkpoint");
    if (slot >= 0) {
      CHECK_MESSAGE(state_hash(w) != ref_hash, name << " is not in the state hash");
    } else {
      CHECK_MESSAGE(!validate_world(w).empty(), name << " disagrees with the key and validation accepts it");
    }
  }
};

}  // namespace

TEST_CASE("every listed field of every SoA struct is in the checkpoint and in the hash (or checked)") {
  const World ref = full_world();
  REQUIRE(ref.contacts.size() > 0);
  REQUIRE(ref.wall_contacts.size() > 0);
  REQUIRE(ref.bonds.size() > 0);
  REQUIRE(validate_world(ref).empty());
  Probe p{ref, state_hash(ref), payload(ref)};
  // Each field in turn, through the lists themselves: a field added to a list
  // is probed here without touching this test.
#define BRECCIA_PROBE(part, T, name, slot, doc)   \
  {                                               \
    World w = ref;                                \
    p.check(w, w.part.name, #part "." #name, slot); \
  }
#define BRECCIA_PROBE_BODIES(T, name, slot, doc) BRECCIA_PROBE(bodies, T, name, slot, doc)
#define BRECCIA_PROBE_BONDS(T, name, slot, doc) BRECCIA_PROBE(bonds, T, name, slot, doc)
#define BRECCIA_PROBE_CONTACTS(T, name, slot, doc) BRECCIA_PROBE(contacts, T, name, slot, doc)
#define BRECCIA_PROBE_WALL_CONTACTS(T, name, slot, doc) BRECCIA_PROBE(wall_contacts, T, name, slot, doc)
  BRECCIA_BODIES_FIELDS(BRECCIA_PROBE_BODIES)
  BRECCIA_BODY_VERTEX_FIELDS(BRECCIA_PROBE_BODIES)
  BRECCIA_BONDS_FIELDS(BRECCIA_PROBE_BONDS)
  BRECCIA_CONTACTS_FIELDS(BRECCIA_PROBE_CONTACTS)
  BRECCIA_WALL_CONTACTS_FIELDS(BRECCIA_PROBE_WALL_CONTACTS)
  // 25 + 21 + 11 + 11 fields today; the count guards against a list macro
  // that expands to nothing.
  CHECK(p.fields == 68);
}

TEST_CASE("the hash lists each SoA field once, under its struct's name") {
  const World ref = full_world();
  std::vector<std::string> names;
  for (const auto& h : array_hashes(ref)) names.push_back(h.name);
  for (const char* want : {"bodies.x", "bodies.inv_mass", "bodies.local", "bonds.moment", "contacts.key",
                           "contacts.area", "wall_contacts.ft"}) {
    int seen = 0;
    for (const auto& n : names) seen += n == want;
    CHECK_MESSAGE(seen == 1, want);
  }
  // The key's halves are not hashed (the key is).
  for (const auto& n : names) CHECK(n != "contacts.i");
}
