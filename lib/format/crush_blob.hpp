// A crush's part of a checkpoint (protocol/crush.hpp): its spec and state as
// the checkpoint's opaque protocol blob, "CRSH" + version + a cereal
// portable-binary image. The series the grain is made of travels as a whole
// biaxial protocol blob (format/protocol_blob.hpp) inside it, so every
// material, bond and strength setting a biaxial spec holds (today's and
// those added later) is saved the same way for both tests.
#pragma once
#include <string>
#include <string_view>

#include "protocol/crush.hpp"

namespace breccia {

inline constexpr std::uint32_t kCrushBlobVersion = 1;

struct CrushImage {
  CrushSpec spec;
  CrushState state;
};

/// Whether a protocol blob is a crush's (its "CRSH" tag).
bool is_crush_blob(std::string_view blob);

std::string encode_crush(const CrushImage& c);
/// The settings alone, in the blob's encoding (a campaign's hash covers them).
std::string encode_crush_settings(const CrushSettings& s);
/// Throws FileError (format/file_io.hpp) on a malformed blob.
CrushImage decode_crush(std::string_view blob);
/// The blob without what never changes the bits (the name, threads, SIMD
/// level), for protocol_hash; throws FileError as decode_crush.
std::string canonical_crush_blob(std::string_view blob);

}  // namespace breccia
