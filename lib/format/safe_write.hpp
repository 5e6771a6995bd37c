// The one way breccia writes a file: to the regular file a path names (through
// symlinks), never over a device, fifo, socket or directory, every write,
// fsync and close checked, and a result file appears whole or not at all
// (docs/reliability.md).
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace breccia {

/// Where a write to `path` lands: `path` itself, or the end of its symlink
/// chain (a dangling link names the file to create). Throws FileError when
/// that is not a regular file (it would be destroyed or misused by a write),
/// when its directory does not exist, or when the chain loops.
std::string resolve_write_target(const std::string& path);

/// A file written whole or not at all: bytes go to "<target>.tmp.<pid>" beside
/// the resolved target; commit() checks every write, fsyncs, closes, renames
/// over the target (keeping an existing file's permissions) and syncs the
/// directory. Destroyed without commit(), or after any failure, it removes
/// the temporary and leaves the target as it was. Temporaries left by a
/// process that no longer exists (kill -9) are removed when the next one is
/// created beside the same target.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  /// Buffered; throws FileError (naming the path and the system's reason,
  /// e.g. "No space left on device") when the data cannot be written.
  void write(std::string_view s);
  void write(std::span<const std::uint8_t> b) { write({reinterpret_cast<const char*>(b.data()), b.size()}); }
  AtomicFile& operator<<(std::string_view s) {
    write(s);
    return *this;
  }
  void commit();

  const std::string& path() const { return path_; }
  const std::string& target() const { return target_; }

 private:
  void flush_buffer();
  void discard() noexcept;
  std::string path_, target_, tmp_;
  std::string buf_;
  int fd_ = -1;
};

/// write_file_atomic for text (a whole result file: JSON, Markdown, CSV).
void write_text_atomic(const std::string& path, std::string_view text);

/// Opens `path` for streaming (a run record, which must stay readable up to
/// its last complete chunk when the process dies): the resolved regular
/// target, created or truncated. Returns a file descriptor; FileError if the
/// target is not a regular file or cannot be opened.
int open_stream_target(const std::string& path);

/// Writes all of `b` to `fd` (retrying short writes and EINTR); false with
/// errno set on failure.
bool write_all(int fd, const void* data, std::size_t n);

}  // namespace breccia
