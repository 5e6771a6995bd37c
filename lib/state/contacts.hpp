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

// The fields of Contacts, one line each (state/fields.hpp): this list declares
// them and drives resize, the checkpoint, the hash and validation.
#define BRECCIA_CONTACTS_FIELDS(X)                                                \
  X(std::uint64_t, key, 0, "pair_key(i, j), strictly increasing")                 \
  X(std::int32_t, i, BRECCIA_FROM_KEY, "first body (high half of key)")          \
  X(std::int32_t, j, BRECCIA_FROM_KEY, "second body, i < j (low half of key)")   \
  X(double, ft, 1, "shear force along t = perp(n) (history), N")                  \
  X(double, fn, 2, "normal force >= 0, N (on j, along n); output of the step")    \
  X(double, nx, 3, "unit normal from i to j")                                     \
  X(double, ny, 4, "")                                                            \
  X(double, px, 5, "contact point, m")                                            \
  X(double, py, 6, "")                                                            \
  X(double, depth, 7, "area / chord length, m")                                   \
  X(double, area, 8, "overlap area, m^2")

struct Contacts {
  BRECCIA_CONTACTS_FIELDS(BRECCIA_DECLARE_FIELD)

  std::size_t size() const { return key.size(); }
  void clear();
  void resize(std::size_t n);
};

/// A body touching a wall; key = pair_key(wall, body), sorted.
#define BRECCIA_WALL_CONTACTS_FIELDS(X)                                 \
  X(std::uint64_t, key, 0, "pair_key(wall, body), strictly increasing") \
  X(std::int32_t, wall, BRECCIA_FROM_KEY, "")                           \
  X(std::int32_t, body, BRECCIA_FROM_KEY, "")                           \
  X(double, ft, 1, "shear history, N")                                  \
  X(double, fn, 2, "normal force >= 0 on the body, N")                  \
  X(double, nx, 3, "unit normal, from the wall into the body")          \
  X(double, ny, 4, "")                                                  \
  X(double, px, 5, "contact point, m")                                  \
  X(double, py, 6, "")                                                  \
  X(double, depth, 7, "m")                                              \
  X(double, area, 8, "overlap area, m^2")

struct WallContacts {
  BRECCIA_WALL_CONTACTS_FIELDS(BRECCIA_DECLARE_FIELD)

  std::size_t size() const { return key.size(); }
  void clear();
  void resize(std::size_t n);
};

}  // namespace breccia
