// The protocol's part of a checkpoint: the test's spec and its stage and
// controller state, as the checkpoint's opaque blob ("BIAX" + version + a
// cereal portable-binary image), so `breccia resume` continues a test exactly.
#pragma once
#include <string>
#include <string_view>

#include "protocol/biaxial.hpp"

namespace breccia {

/// Version 2 adds the calibration scales, B-inf and the servo's integral gain;
/// version 3 the bond strength law and the derived time step; version 4 the
/// flexible boundary's fading perimeter (prev_body). A blob is written at the
/// lowest version that holds it, so a test without these keeps the version 2
/// bytes (and protocol hash) it always had.
inline constexpr std::uint32_t kProtocolBlobVersion = 4;

struct ProtocolImage {
  BiaxialSpec spec;
  BiaxialState state;
  bool shear = true;  ///< whether the test goes on past compaction
};

std::string encode_protocol(const ProtocolImage& p);
/// Throws FileError (format/file_io.hpp) on a malformed blob.
ProtocolImage decode_protocol(std::string_view blob);

/// The protocol hash: XXH3-64 of everything in a protocol blob that changes
/// the future of a test (its spec, stage, controller state and whether it
/// shears), that is the blob without the test's name, its thread count and
/// SIMD level (which never change the bits). 0 for an empty blob (a world
/// with no protocol), so that the state hash of every world is unchanged
/// and the two hashes together identify a run's future. A blob that does
/// not decode hashes as its raw bytes.
std::uint64_t protocol_hash(std::string_view blob);

/// What differs between two protocol blobs, as "field a -> b" items joined
/// by "; " (empty when their protocol hashes are equal).
std::string protocol_difference(std::string_view a, std::string_view b);

}  // namespace breccia
