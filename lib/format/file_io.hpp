// Low-level file plumbing shared by checkpoints and run records: the error type,
// bounded little-endian byte readers/writers, whole-file reads and crash-safe
// writes (docs/file-formats.md).
#pragma once
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace breccia {

/// A file (or in-memory image) that cannot be read or written. The message says
/// what is wrong and, when it applies, at which byte offset.
class FileError : public std::runtime_error {
 public:
  static constexpr std::uint64_t kNoOffset = ~std::uint64_t{0};
  explicit FileError(const std::string& what, std::uint64_t offset = kNoOffset);
  /// Byte offset in the file of the problem, or kNoOffset.
  std::uint64_t offset() const { return offset_; }
  /// The message without the " (at byte N)" suffix.
  const std::string& detail() const { return detail_; }
  /// The same error with `prefix` (e.g. the path and ": ") in front.
  FileError with_prefix(const std::string& prefix) const;

 private:
  std::string detail_;
  std::uint64_t offset_;
};

/// Appends little-endian fixed-width values (the canonical on-disk encoding).
class ByteWriter {
 public:
  std::vector<std::uint8_t> bytes;
  void u8(std::uint8_t v) { bytes.push_back(v); }
  void u16(std::uint16_t v) { put(v, 2); }
  void u32(std::uint32_t v) { put(v, 4); }
  void u64(std::uint64_t v) { put(v, 8); }
  void i32(std::int32_t v) { put(static_cast<std::uint32_t>(v), 4); }
  void i64(std::int64_t v) { put(static_cast<std::uint64_t>(v), 8); }
  void f64(double v);
  void raw(const void* data, std::size_t n);
  void raw(std::string_view s) { raw(s.data(), s.size()); }
  /// `s` padded with NULs to exactly n bytes (s.size() < n so one NUL remains).
  void fixed_string(std::string_view s, std::size_t n);

 private:
  void put(std::uint64_t v, int n) {
    for (int k = 0; k < n; ++k) bytes.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
  }
};

/// Reads little-endian values from a span; every read is bounds-checked and a
/// short read throws FileError naming the field and the file offset
/// (base + position), so nothing is ever read past the end.
class ByteReader {
 public:
  ByteReader(std::span<const std::uint8_t> data, std::uint64_t base_offset = 0) : d_(data), base_(base_offset) {}
  std::uint8_t u8(const char* what) { return static_cast<std::uint8_t>(get(1, what)); }
  std::uint16_t u16(const char* what) { return static_cast<std::uint16_t>(get(2, what)); }
  std::uint32_t u32(const char* what) { return static_cast<std::uint32_t>(get(4, what)); }
  std::uint64_t u64(const char* what) { return get(8, what); }
  std::int32_t i32(const char* what) { return static_cast<std::int32_t>(u32(what)); }
  std::int64_t i64(const char* what) { return static_cast<std::int64_t>(u64(what)); }
  double f64(const char* what);
  /// A view of the next n bytes (checked against the remaining size first).
  std::span<const std::uint8_t> bytes(std::uint64_t n, const char* what);
  std::string string(std::uint64_t n, const char* what);
  std::size_t pos() const { return p_; }
  std::size_t remaining() const { return d_.size() - p_; }
  /// File offset of the next byte.
  std::uint64_t offset() const { return base_ + p_; }
  void skip(std::size_t n, const char* what) { (void)bytes(n, what); }

 private:
  std::uint64_t get(int n, const char* what);
  std::span<const std::uint8_t> d_;
  std::uint64_t base_;
  std::size_t p_ = 0;
};

/// "a directory", "a fifo", "a character device"...: what a non-regular file is.
const char* file_type_name(unsigned mode);

/// The one way breccia reads a file: a regular file opened for bounded reads.
/// The path (through its links) is stat'ed first and anything else (a
/// directory, a device such as /dev/zero, a fifo, a socket) is refused
/// unopened, naming what it is; the open itself is non-blocking and fstat'ed
/// again, so a fifo swapped in between cannot block it either. Reads never go
/// past size() (the size when opened): a reader checks a header read with
/// head() before it reads the rest. Every FileError starts with the path.
class InputFile {
 public:
  explicit InputFile(const std::string& path);
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile();
  const std::string& path() const { return path_; }
  std::uint64_t size() const { return size_; }
  /// The first min(size(), n) bytes.
  std::vector<std::uint8_t> head(std::uint64_t n) const;
  /// Appends bytes [offset, offset + n) to `out`; FileError if they are not
  /// all within size() or the file shrank meanwhile.
  void read_append(std::vector<std::uint8_t>& out, std::uint64_t offset, std::uint64_t n) const;
  /// The whole file; refused unread when it is larger than max_bytes (`what`
  /// names the kind of file in that message).
  std::vector<std::uint8_t> all(std::uint64_t max_bytes, const char* what = "file") const;
  /// XXH3-64 of the whole file, read in blocks (memory does not grow with it).
  std::uint64_t hash() const;

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

/// Caps on files read whole, checked against the file's size before reading:
/// JSON written by breccia (plans, specs, summaries, trackers, calibration
/// caches) and CSV tables read back (table3.csv).
inline constexpr std::uint64_t kMaxJsonBytes = std::uint64_t{16} << 20;
inline constexpr std::uint64_t kMaxTableBytes = std::uint64_t{16} << 20;
/// Bytes read to check a binary file's header (its prefix and whole header),
/// before anything it announces is read.
inline constexpr std::uint64_t kHeaderReadBytes = 4096;

/// Reads a whole regular file (InputFile::all): refused when larger than
/// max_bytes (the size comes from the file system, never from its contents).
std::vector<std::uint8_t> read_file(const std::string& path, std::uint64_t max_bytes, const char* what = "file");
/// The same as text.
std::string read_text_file(const std::string& path, std::uint64_t max_bytes, const char* what = "file");

/// Crash-safe replace (AtomicFile, format/safe_write.hpp): `bytes` go to a temporary
/// beside the regular file `path` names (through symlinks), fsync, rename over
/// it, fsync the directory. A crash or a full disk leaves the old file or the
/// new one, never a partial one; a device, fifo or directory is refused.
void write_file_atomic(const std::string& path, std::span<const std::uint8_t> bytes);

/// fsync of the directory holding `path` (makes a rename or a create durable).
void fsync_parent_dir(const std::string& path);

/// XXH3-64 of a byte range.
std::uint64_t xxh3(std::span<const std::uint8_t> bytes);

/// Writes "0x" and 16 hex digits.
std::string hex64(std::uint64_t v);

/// Endianness marker written as a little-endian u32: a big-endian writer would
/// produce kEndianMarkerSwapped when read back here.
inline constexpr std::uint32_t kEndianMarker = 0x0A0B0C0Du;
inline constexpr std::uint32_t kEndianMarkerSwapped = 0x0D0C0B0Au;

/// The first 12 bytes of each file kind.
inline constexpr char kCheckpointMagic[12] = {'B', 'R', 'E', 'C', 'C', 'I', 'A', '\0', 'C', 'K', 'P', 'T'};
inline constexpr char kRecordMagic[12] = {'B', 'R', 'E', 'C', 'C', 'I', 'A', '\0', 'R', 'E', 'C', 'D'};
enum class FileKind { unknown, checkpoint, record };
/// From the magic at the start of `bytes`.
FileKind file_kind(std::span<const std::uint8_t> bytes);

/// Validates the frozen 24-byte prefix shared by every file kind and every
/// format version, and the header hash that ends every header: magic,
/// endianness marker, then (when `bytes` hold the header) the header hash,
/// so that a damaged version or size field is reported as a damaged header,
/// then the format version (1..max_version; a newer one, whose own header
/// hash matches, names both versions and the writer's library version) and
/// the header size (`header_size`, that of every version this library reads).
/// `verify` false skips the hash (fuzz targets only). Returns the version.
std::uint32_t check_file_prefix(std::span<const std::uint8_t> bytes, const char (&magic)[12], const char* kind,
                                std::uint32_t max_version, std::uint32_t header_size, std::uint64_t base_offset,
                                bool verify = true);

/// The writer's library version after the prefix: BRECCIA_VERSION_STRING, NUL-padded.
inline constexpr std::size_t kLibVersionBytes = 32;

/// Writes what check_file_prefix reads, then the library version (bytes
/// 24..55): the start of the header of every file kind.
void write_file_prefix(ByteWriter& h, const char (&magic)[12], std::uint32_t version, std::size_t header_size);

}  // namespace breccia
