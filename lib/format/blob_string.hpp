// A string inside a protocol blob (a test kind's blob holds its series as a
// whole biaxial blob), in cereal's layout: its length, then its bytes.
// cereal's own loader allocates the length it reads before reading a byte,
// so a damaged length could ask for gigabytes; this one checks it first.
#pragma once
#include <cstddef>
#include <string>

#include <cereal/cereal.hpp>

#include "format/file_io.hpp"

namespace breccia {

/// Reads into `s` a string of at most `max` bytes (the blob's own size);
/// throws FileError naming `what` for a longer length.
template <class A>
void load_blob_string(A& ar, std::string& s, std::size_t max, const char* what) {
  cereal::size_type n = 0;
  ar(cereal::make_size_tag(n));
  if (n > max) throw FileError(std::string(what) + ": a length of " + std::to_string(n) + " bytes exceeds the blob");
  s.resize(static_cast<std::size_t>(n));
  ar(cereal::binary_data(s.data(), s.size()));
}

}  // namespace breccia
