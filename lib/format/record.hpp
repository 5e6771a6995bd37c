// Run records (.brr): a header, the initial checkpoint, then appended chunks,
// each with its own checksum: journalled state-changing calls, state hashes
// every H steps (with the per-array hashes, so a replay can name the array
// that diverged), full checkpoints every C steps, and an end chunk carrying
// the hash of the final state. Each chunk is flushed as it is written, so a
// crash loses at most the chunk being written, and the reader recovers every
// complete chunk before it (docs/file-formats.md).
#pragma once
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "format/checkpoint.hpp"
#include "format/file_io.hpp"
#include "format/state_hash.hpp"
#include "step/world.hpp"

namespace breccia {

/// Version 4: the "boundary" call carries the flexible boundary's fading
/// perimeter. Version 3: the end chunk carries the hash of the final state (in
/// versions 1 and 2 it is empty, so the steps after the last hash chunk are
/// vouched for by no hash). Version 2: every call's arguments in
/// format/call_args.hpp's codec (version 1 encoded "protocol_state"
/// differently). All four are read.
inline constexpr std::uint32_t kRecordFormatVersion = 4;
inline constexpr std::uint32_t kRecordFinalHashVersion = 3;  ///< the first whose end chunk holds a hash
inline constexpr std::size_t kRecordHeaderSize = 80;
inline constexpr std::size_t kChunkHeaderSize = 32;
inline constexpr std::size_t kMaxCallNameBytes = 255;

enum class ChunkType : std::uint32_t { checkpoint = 1, call = 2, hash = 3, end = 4 };
const char* chunk_type_name(ChunkType t);

struct RecordHeader {
  std::uint32_t format_version = 0;
  std::string library_version;
  std::int64_t hash_every = 0;        ///< H, steps (0: none)
  std::int64_t checkpoint_every = 0;  ///< C, steps (0: none)
};

/// Where a complete, checksum-valid chunk lies in the file.
struct ChunkRef {
  ChunkType type{};
  std::int64_t step = 0;
  std::uint64_t offset = 0;          ///< of the chunk header
  std::uint64_t payload_offset = 0;  ///< offset + kChunkHeaderSize
  std::uint64_t length = 0;          ///< payload bytes
};

/// A journalled state-changing call: applied when the world is at `step`,
/// before it is stepped further (calls at one step apply in file order).
struct CallChunk {
  std::int64_t step = 0;
  std::string name;  ///< 1..255 printable ASCII bytes
  std::string args;  ///< serialised arguments (format/call_args.hpp; format/call_registry.hpp lists the calls)
  std::uint32_t format_version = kRecordFormatVersion;  ///< of the record it came from
};

struct HashChunk {
  std::int64_t step = 0;
  std::uint64_t state_hash = 0;
  std::uint64_t layout = 0;       ///< layout_hash() of the writer (its list of arrays)
  std::vector<NamedHash> arrays;  ///< array_hashes() in canonical order
};

/// Appends to a new record. Typical driver loop:
///   RecordWriter rec(path, world, /*hash_every=*/10, /*checkpoint_every=*/1000);
///   for (...) { step_world(world); rec.after_step(world); }
///   rec.close();
/// Write errors throw FileError.
class RecordWriter {
 public:
  /// Creates (truncates) `path` (the regular file it names, through
  /// symlinks; a device, fifo or directory is refused) and writes the header
  /// and the initial checkpoint of `w`, synced to disk. hash_every / checkpoint_every <= 0
  /// disable that kind of chunk.
  RecordWriter(const std::string& path, const World& w, std::int64_t hash_every, std::int64_t checkpoint_every,
               std::string_view protocol_blob = {});
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;
  /// Closes the file without an end chunk if close() was not called: the
  /// writer never saw the final state, so the record reads as not closed.
  ~RecordWriter();

  /// Journals a call at the current step (the step of the last after_step, or
  /// of the initial world). Generic: `args` are opaque bytes.
  void record_call(std::string_view name, std::string_view args);
  void record_call(std::int64_t step, std::string_view name, std::string_view args);

  /// After each step (or batch of steps): a hash chunk when a multiple of H
  /// was reached since the last one, a checkpoint chunk likewise for C.
  void after_step(const World& w, std::string_view protocol_blob = {});

  /// Unconditional hash / checkpoint chunks at w.step.
  void write_hash(const World& w);
  void write_checkpoint(const World& w, std::string_view protocol_blob = {});

  /// Writes the end chunk at w.step with the hash of `w`, the final state
  /// (after every journalled call), syncs and closes. Idempotent.
  void close(const World& w);
  bool is_open() const { return fd_ >= 0; }
  std::int64_t step() const { return step_; }
  const std::string& path() const { return path_; }
  std::int64_t chunks_written() const { return chunks_; }
  /// Checkpoint chunks written so far (the initial one included).
  std::int64_t checkpoints_written() const { return checkpoints_; }

 private:
  void write_chunk(ChunkType type, std::int64_t step, std::span<const std::uint8_t> payload, bool sync);
  int fd_ = -1;
  std::string path_;
  std::int64_t hash_every_ = 0, checkpoint_every_ = 0;
  std::int64_t step_ = 0, last_hash_ = 0, last_ckpt_ = 0;
  std::int64_t last_chunk_step_ = 0;
  std::int64_t chunks_ = 0;
  std::int64_t checkpoints_ = 0;
  std::uint64_t offset_ = 0;
};

/// Reads a record: validates the header (FileError if it is bad: nothing can
/// be recovered then), then scans chunks until the end of the file or the
/// first one that is truncated or fails its checksum; that point and the
/// reason are reported, every chunk before it is available.
class RecordReader {
 public:
  /// From a file: its header is read and checked first, then each chunk's
  /// header before its payload (InputFile: regular files only).
  explicit RecordReader(const std::string& path);
  explicit RecordReader(const InputFile& f);
  explicit RecordReader(std::vector<std::uint8_t> bytes, std::string name = "record");

  const std::string& name() const { return name_; }
  const RecordHeader& header() const { return header_; }
  const std::vector<ChunkRef>& chunks() const { return chunks_; }
  /// Indices into chunks() of the checkpoint chunks; [0] is the initial one.
  std::vector<std::size_t> checkpoint_chunks() const;
  /// Ended with an end chunk and nothing after it.
  bool complete() const { return complete_; }
  /// Complete, and its end chunk carries the final state's hash (version 3 on).
  bool has_final_hash() const { return complete_ && !chunks_.empty() && chunks_.back().length > 0; }
  /// The scan stopped at a whole, checksum-valid chunk that breaks the
  /// format's rules (a step going back, an unknown type, an end chunk without
  /// its hash): not what a crash or a cut leaves, but a corrupt or forged record.
  bool tail_corrupt() const { return tail_corrupt_; }
  /// Empty when every byte of the file was accounted for.
  const std::string& tail_error() const { return tail_error_; }
  /// Offset where the valid part ends (the start of a bad tail, or the file size).
  std::uint64_t valid_end() const { return valid_end_; }
  std::uint64_t file_size() const { return size_; }

  std::span<const std::uint8_t> payload(const ChunkRef& c) const;
  CallChunk call(const ChunkRef& c) const;
  /// A hash chunk, or the final hash of a version 3 end chunk.
  HashChunk hash(const ChunkRef& c) const;
  CheckpointInfo checkpoint_info(const ChunkRef& c) const;
  LoadedCheckpoint checkpoint(const ChunkRef& c) const;

 private:
  void scan(const InputFile* f);
  /// The chunk at `off`: appended (empty result), or why it ends the valid part.
  std::string scan_chunk(const InputFile* f, std::uint64_t off);
  /// Makes bytes_ hold the file's first `end` bytes (from `f`, if any).
  void fetch(const InputFile* f, std::uint64_t end);
  std::string name_;
  std::vector<std::uint8_t> bytes_;  ///< the file's first bytes: those scanned
  std::uint64_t size_ = 0;           ///< of the file
  RecordHeader header_;
  std::vector<ChunkRef> chunks_;
  bool complete_ = false;
  bool tail_corrupt_ = false;
  std::string tail_error_;
  std::uint64_t valid_end_ = 0;
};

/// The names of state_arrays(), in canonical order.
const std::vector<std::string>& state_array_names();

/// Chunk payload encodings (exposed for tests and tools).
std::vector<std::uint8_t> encode_call_payload(std::string_view name, std::string_view args);
std::vector<std::uint8_t> encode_hash_payload(std::uint64_t state_hash, const std::vector<NamedHash>& arrays);

/// The World of a checkpoint file, or of the last embedded checkpoint of a
/// record (what `breccia diff` and `breccia export` read).
LoadedCheckpoint load_any_state(const std::string& path);

}  // namespace breccia
