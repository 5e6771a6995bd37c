// Field lists of the structure-of-arrays structs. Each struct (Bodies, Bonds,
// Contacts, WallContacts) is declared from one X-macro list,
//   X(element type, name, hash slot, doc)
// and the same list drives resize, the checkpoint (format/serialize.hpp), the
// state hash (format/state_arrays.cpp) and validation (format/checkpoint.cpp), so a
// new field is one line and cannot be left out of the hash or the checkpoint.
//
// The list's order is the checkpoint's payload order. The hash slot is the
// field's place in the state hash within its struct (the hash predates the
// lists and orders a few fields differently; a new field takes the next slot).
// BRECCIA_FROM_KEY marks ids that are the two halves of the pair key: saved,
// checked against the key on load, and not hashed (the key is).
#pragma once
#include <cstddef>
#include <vector>

#define BRECCIA_FROM_KEY (-1)
#define BRECCIA_DECLARE_FIELD(T, name, hash, doc) std::vector<T> name;
#define BRECCIA_SHRINK_FIELD(T, name, hash, doc) name.shrink_to_fit();

namespace breccia {

/// True when the hash slots of a list (BRECCIA_FROM_KEY excluded) are
/// 0..k-1, each once: checked at compile time for every list.
template <std::size_t N>
constexpr bool hash_slots_are_a_permutation(const int (&slot)[N]) {
  int k = 0;
  for (int s : slot) k += s >= 0;
  for (int want = 0; want < k; ++want) {
    int seen = 0;
    for (int s : slot) seen += s == want;
    if (seen != 1) return false;
  }
  return true;
}

}  // namespace breccia
