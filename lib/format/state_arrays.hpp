// The canonical list of state arrays: one place that names every array of the
// state, in a fixed order, so the hash, diff and replay reports agree on names.
#pragma once
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "step/world.hpp"

namespace breccia {

enum class ElemType : std::uint8_t { f64 = 0, i32 = 1, u8 = 2, u64 = 3, i64 = 4 };

/// A read-only view of one state array.
struct ArrayView {
  std::string_view name;  ///< e.g. "bodies.x"
  ElemType type;
  const void* data;
  std::size_t count;  ///< elements
  std::size_t elem_size() const;
  std::size_t bytes() const { return count * elem_size(); }
};

/// Every array of the state, in canonical order. Scalars (step, time, rng,
/// config, walls, break events) are packed into small arrays of their own so
/// that they are hashed and diffed like the rest. The views into `w` stay
/// valid while `w` is not modified; `scalars` owns the packed copies.
struct StateArrays {
  std::vector<ArrayView> arrays;
  std::vector<std::vector<double>> scalars_f64;
  std::vector<std::vector<std::int64_t>> scalars_i64;
};
StateArrays state_arrays(const World& w);

}  // namespace breccia
