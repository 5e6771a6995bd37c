// Checkpoints (.brc): the complete state of a World plus an opaque protocol
// blob, in one self-validating file (byte layout in docs/file-formats.md).
//
// The protocol layer (stages, controllers, measurements needed to continue)
// serialises itself into `protocol_blob`; the checkpoint stores those bytes
// verbatim and never interprets them. The blob should start with its own tag
// and version so that the protocol layer can evolve independently.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "format/file_io.hpp"
#include "step/world.hpp"

namespace breccia {

/// Checkpoint format version written by this library; it reads 1..this.
/// Version 2 appends each wall's servo_integral after the protocol blob.
inline constexpr std::uint32_t kCheckpointFormatVersion = 2;
inline constexpr std::size_t kCheckpointHeaderSize = 128;
/// Limits on sizes read from a header, checked before anything is allocated.
inline constexpr std::uint64_t kMaxCheckpointPayload = std::uint64_t{1} << 34;     // 16 GiB uncompressed
inline constexpr std::uint64_t kMaxCheckpointCompressed = std::uint64_t{1} << 34;  // 16 GiB on disk

/// The decoded fixed header of a checkpoint.
struct CheckpointInfo {
  std::uint32_t format_version = 0;
  std::string library_version;  ///< of the writer
  std::uint64_t layout_hash = 0;
  std::uint64_t payload_size = 0;     ///< uncompressed image, bytes
  std::uint64_t compressed_size = 0;  ///< zstd frame, bytes
  std::uint64_t payload_hash = 0;     ///< XXH3-64 of the zstd frame
  std::uint64_t state_hash = 0;       ///< state_hash() of the World
  std::int64_t step = 0;
  double time = 0.0;  ///< s
  std::uint64_t file_size() const { return kCheckpointHeaderSize + compressed_size; }
};

struct LoadedCheckpoint {
  World world;
  std::string protocol_blob;
  CheckpointInfo info;
};

/// What the decoder checks; everything by default. Turning checksums off is
/// for the fuzz targets only (so that they reach the decompressor and the
/// deserialiser); structural validation is never skipped.
struct DecodeOptions {
  bool verify_checksums = true;
};

/// The layout hash of this library: XXH3-64 of the names and element types of
/// state_arrays(), in order. A file with another layout is refused.
std::uint64_t layout_hash();

/// The checkpoint image of `w` and `protocol_blob` (the bytes of a .brc file).
std::vector<std::uint8_t> encode_checkpoint(const World& w, std::string_view protocol_blob = {});

/// Parses and validates the fixed header only (magic, endianness, header
/// checksum, version, layout, sizes against their limits), from `bytes`
/// holding at least the header. `base_offset` is the image's offset in its
/// file, for error messages.
CheckpointInfo read_checkpoint_header(std::span<const std::uint8_t> bytes, std::uint64_t base_offset = 0,
                                      const DecodeOptions& opt = {});
/// FileError unless an image of `image_size` bytes is exactly what `info`
/// announces (shorter: truncated; longer: bytes after the payload).
void check_checkpoint_extent(const CheckpointInfo& info, std::uint64_t image_size, std::uint64_t base_offset = 0);
/// Both, on a whole image.
CheckpointInfo read_checkpoint_info(std::span<const std::uint8_t> bytes, std::uint64_t base_offset = 0,
                                    const DecodeOptions& opt = {});

/// Decodes an image into a fresh World: header, sizes, payload checksum,
/// decompression, deserialisation, structural validation of the World, and
/// the state hash, in that order. Throws FileError; nothing is shared with
/// any caller-owned World, so a failure changes nothing.
LoadedCheckpoint decode_checkpoint(std::span<const std::uint8_t> bytes, std::uint64_t base_offset = 0,
                                   const DecodeOptions& opt = {});

/// Writes a checkpoint crash-safely (temporary file, fsync, rename, fsync dir).
void save_checkpoint(const std::string& path, const World& w, std::string_view protocol_blob = {});

/// The image of a checkpoint file, read bounded: its header first (checked),
/// then exactly the bytes that header announces. FileError messages start
/// with the path.
std::vector<std::uint8_t> read_checkpoint_file(const InputFile& f);
/// Reads and decodes a checkpoint file; FileError messages start with the path.
LoadedCheckpoint load_checkpoint(const InputFile& f);
LoadedCheckpoint load_checkpoint(const std::string& path);

/// Empty when `w` is structurally valid (array lengths agree, every index is in
/// range, contact keys sorted and consistent, enums in range), otherwise what
/// is wrong. A World that passes can be stepped without out-of-bounds access.
std::string validate_world(const World& w);

/// Refreshes what loading does not store (world-frame vertices) and drops the
/// derived caches, so a loaded World steps exactly as the saved one would have.
void prepare_loaded_world(World& w);

}  // namespace breccia
