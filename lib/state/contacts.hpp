// Persistent contacts between unbonded bodies, kept sorted by pair key (i < j).
// The shear spring ft is history: it survives from step to step while the pair
// overlaps, and is dropped when the overlap vanishes (docs/model.md section 2).
#pragma once
#include <cstdint>
#include <vector>

namespace breccia {

inline constexpr std::uint64_t pair_key(std::int32_t i, std::int32_t j) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 32) |
         static_cast<std::uint32_t>(j);
}

struct Contacts {
  std::vector<std::uint64_t> key;  ///< pair_key(i, j), strictly increasing
  std::vector<std::int32_t> i, j;  ///< bodies, i < j
  std::vector<double> ft;          ///< shear force along t = perp(n) (history), N
  // Results of the last force evaluation (outputs; recomputed each step).
  std::vector<double> fn;          ///< normal force >= 0, N (on j, along n)
  std::vector<double> nx, ny;      ///< unit normal from i to j
  std::vector<double> px, py;      ///< contact point, m
  std::vector<double> depth;       ///< area / chord length, m
  std::vector<double> area;        ///< overlap area, m^2

  std::size_t size() const { return key.size(); }
  void clear();
  void resize(std::size_t n);
};

/// A body touching a wall; key = pair_key(wall, body), sorted.
struct WallContacts {
  std::vector<std::uint64_t> key;
  std::vector<std::int32_t> wall, body;
  std::vector<double> ft;          ///< shear history, N
  std::vector<double> fn, nx, ny, px, py, depth, area;

  std::size_t size() const { return key.size(); }
  void clear();
  void resize(std::size_t n);
};

}  // namespace breccia
