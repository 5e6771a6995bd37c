// Fuzz target: the checkpoint reader (format/checkpoint.hpp). Any input must give a
// FileError or a World that passes validation; never a crash, a leak or UB.
// Decoding runs twice: as shipped, and with checksums off so that mutations
// reach the decompressor and the deserialiser instead of stopping at the XXH3.
#include <cstddef>
#include <cstdint>
#include <span>

#include "format/checkpoint.hpp"
#include "format/state_hash.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace breccia;
  const std::span<const std::uint8_t> bytes(data, size);
  for (const bool verify : {true, false}) {
    try {
      const LoadedCheckpoint c = decode_checkpoint(bytes, 0, DecodeOptions{verify});
      // What was accepted is consistent: it re-encodes and decodes, checksums on,
      // to the same state.
      const auto again = encode_checkpoint(c.world, c.protocol_blob);
      const LoadedCheckpoint d = decode_checkpoint(again);
      if (state_hash(d.world) != state_hash(c.world) || d.protocol_blob != c.protocol_blob) __builtin_trap();
    } catch (const FileError&) {
    }
  }
  return 0;
}
