#include "format/state_hash.hpp"

#include <cstdio>
#include <xxhash.h>

#include "format/state_arrays.hpp"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the canonical encoding is little-endian");

namespace breccia {

std::vector<NamedHash> array_hashes(const World& w) {
  const StateArrays s = state_arrays(w);
  std::vector<NamedHash> out;
  out.reserve(s.arrays.size());
  XXH3_state_t* st = XXH3_createState();
  for (const ArrayView& a : s.arrays) {
    XXH3_64bits_reset(st);
    XXH3_64bits_update(st, a.name.data(), a.name.size());
    const std::uint64_t header[2] = {static_cast<std::uint64_t>(a.type), a.count};
    XXH3_64bits_update(st, header, sizeof header);
    if (a.count) XXH3_64bits_update(st, a.data, a.bytes());
    out.push_back({std::string(a.name), XXH3_64bits_digest(st)});
  }
  XXH3_freeState(st);
  return out;
}

std::uint64_t state_hash(const World& w) {
  const auto hs = array_hashes(w);
  std::vector<std::uint64_t> v;
  v.reserve(hs.size());
  for (const auto& h : hs) v.push_back(h.hash);
  return XXH3_64bits(v.data(), v.size() * sizeof(std::uint64_t));
}

std::string hash_hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace breccia
