// Persistent contacts between unbonded bodies, kept sorted by pair key (i < j).
// The shear spring ft is history: it survives from step to step while the pair
// overlaps, and is dropped when the overlap vanishes (docs/model.md section 2).
#pragma once
#include <cstdint>
#include <vector>

#include "state/fields.hpp"

namespace breccia {

inline constexpr std::uint64_t pair_key(std::int32_t i, std::int32_t j) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) |
         static_cast<std::uint32_t>(j);
}

// The fields of a list of touching pairs (Contacts: two bodies; WallContacts:
// a wall and a body), one line each (state/fields.hpp): this list declares
// them and drives resize, the checkpoint, the hash and validation.
#define BRECCIA_PAIR_CONTACT_FIELDS(X, first, second)                                       \
  X(std::uint64_t, key, 0, "pair_key(first, second), strictly increasing")                  \
  X(std::int32_t, first, BRECCIA_FROM_KEY, "high half of key")                              \
  X(std::int32_t, second, BRECCIA_FROM_KEY, "low half of key")                              \
  X(double, ft, 1, "shear force along t = perp(n) (history), N")                            \
  X(double, fn, 2, "normal force >= 0 on the second, along n, N; output of the step")      \
  X(double, nx, 3, "unit normal from the first to the second")                              \
  X(double, ny, 4, "")                                                                      \
  X(double, px, 5, "contact point, m")                                                      \
  X(double, py, 6, "")                                                                      \
  X(double, depth, 7, "area / chord length, m")                                             \
  X(double, area, 8, "overlap area, m^2")
#define BRECCIA_CONTACTS_FIELDS(X) BRECCIA_PAIR_CONTACT_FIELDS(X, i, j)
#define BRECCIA_WALL_CONTACTS_FIELDS(X) BRECCIA_PAIR_CONTACT_FIELDS(X, wall, body)

/// Bodies i < j in contact, key = pair_key(i, j), sorted.
struct Contacts {
  BRECCIA_CONTACTS_FIELDS(BRECCIA_DECLARE_FIELD)

  std::size_t size() const { return key.size(); }
  void clear();
  void resize(std::size_t n);
};

/// A body touching a wall; key = pair_key(wall, body), sorted.
struct WallContacts {
  BRECCIA_WALL_CONTACTS_FIELDS(BRECCIA_DECLARE_FIELD)

  std::size_t size() const { return key.size(); }
  void clear();
  void resize(std::size_t n);
};

}  // namespace breccia
