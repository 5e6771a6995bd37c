// The protocol's part of a checkpoint: the test's spec and its stage and
// controller state, as the checkpoint's opaque blob ("BIAX" + version + a
// cereal portable-binary image), so `breccia resume` continues a test exactly.
#pragma once
#include <string>
#include <string_view>

#include "protocol/biaxial.hpp"

namespace breccia {

/// Version 2 adds the calibration scales, B-inf and the servo's integral gain.
inline constexpr std::uint32_t kProtocolBlobVersion = 2;

struct ProtocolImage {
  BiaxialSpec spec;
  BiaxialState state;
  bool shear = true;  ///< whether the test goes on past compaction
};

std::string encode_protocol(const ProtocolImage& p);
/// Throws FileError (io/file_io.hpp) on a malformed blob.
ProtocolImage decode_protocol(std::string_view blob);

}  // namespace breccia
