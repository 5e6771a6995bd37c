// Array-by-array comparison of two states (names from format/state_arrays.hpp):
// what `breccia diff` prints and what replay uses to find the first differing
// index of a diverged array.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "format/state_arrays.hpp"
#include "step/world.hpp"

namespace breccia {

struct ArrayDiff {
  std::string name;
  ElemType type = ElemType::f64;
  std::size_t count_a = 0, count_b = 0;
  /// Elements whose bits differ, plus |count_a - count_b| for a length change.
  std::size_t mismatches = 0;
  /// First differing element (flat index: packed arrays such as "walls" or
  /// "bodies.local" count their scalars), -1 when identical.
  std::int64_t first_index = -1;
  double first_a = 0.0, first_b = 0.0;  ///< values there (0 past the end of one)
  /// Over the common prefix, of the values as doubles: max |a - b| and max
  /// |a - b| / max(|a|, |b|) (NaN and infinities count as mismatches only).
  double max_abs = 0.0, max_rel = 0.0;
  bool identical() const { return mismatches == 0; }
};

struct WorldDiff {
  std::vector<ArrayDiff> arrays;  ///< every array, in canonical order
  bool identical() const;
  /// The first array (canonical order) that differs, or nullptr.
  const ArrayDiff* first_difference() const;
  const ArrayDiff* find(std::string_view name) const;
};

/// Compares bit patterns, so identical means bit-identical (NaN payloads too).
WorldDiff diff_worlds(const World& a, const World& b);

/// A table: one line per differing array (or "identical").
std::string format_diff(const WorldDiff& d, bool all_arrays = false);

}  // namespace breccia
