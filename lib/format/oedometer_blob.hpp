// An oedometer test's part of a checkpoint (protocol/oedometer.hpp): its spec
// and state as the checkpoint's opaque protocol blob, "OEDO" + version + a
// cereal portable-binary image. The series travels as a whole biaxial
// protocol blob inside it (as in a crush's blob), and the state holds every
// stage recorded so far, so a resumed test writes the same tables.
#pragma once
#include <string>
#include <string_view>

#include "protocol/oedometer.hpp"

namespace breccia {

inline constexpr std::uint32_t kOedometerBlobVersion = 1;

struct OedometerImage {
  OedometerSpec spec;
  OedometerState state;
};

/// Whether a protocol blob is an oedometer test's (its "OEDO" tag).
bool is_oedometer_blob(std::string_view blob);

std::string encode_oedometer(const OedometerImage& c);
/// The settings alone, in the blob's encoding (a campaign's hash covers them).
std::string encode_oedometer_settings(const OedometerSettings& s);
/// Throws FileError (format/file_io.hpp) on a malformed blob.
OedometerImage decode_oedometer(std::string_view blob);
/// The blob without what never changes the bits (the name, threads, SIMD
/// level), for protocol_hash; throws FileError as decode_oedometer.
std::string canonical_oedometer_blob(std::string_view blob);

}  // namespace breccia
