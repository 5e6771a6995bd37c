// The state hash: XXH3-64 over the canonical encoding of every state array
// (format/state_arrays.hpp), the witness of determinism (docs/determinism.md).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "step/world.hpp"

namespace breccia {

/// XXH3-64 of one array's name, element type, count and little-endian bytes.
struct NamedHash {
  std::string name;
  std::uint64_t hash;
};
std::vector<NamedHash> array_hashes(const World& w);

/// XXH3-64 over the sequence of array hashes.
std::uint64_t state_hash(const World& w);

/// 16 lower-case hex digits.
std::string hash_hex(std::uint64_t h);

}  // namespace breccia
