#include "format/file_io.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <xxhash.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "file formats assume a little-endian host");

namespace breccia {

namespace {
std::string with_offset(const std::string& what, std::uint64_t off) {
  if (off == FileError::kNoOffset) return what;
  return what + " (at byte " + std::to_string(off) + ")";
}
std::string errno_text() { return std::strerror(errno); }
}  // namespace

FileError::FileError(const std::string& what, std::uint64_t offset)
    : std::runtime_error(with_offset(what, offset)), detail_(what), offset_(offset) {}

FileError FileError::with_prefix(const std::string& prefix) const { return FileError(prefix + detail_, offset_); }

void ByteWriter::f64(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, 8);
  u64(u);
}

void ByteWriter::raw(const void* data, std::size_t n) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  bytes.insert(bytes.end(), p, p + n);
}

void ByteWriter::fixed_string(std::string_view s, std::size_t n) {
  if (s.size() >= n) s = s.substr(0, n - 1);
  raw(s);
  bytes.insert(bytes.end(), n - s.size(), 0);
}

std::uint64_t ByteReader::get(int n, const char* what) {
  if (remaining() < static_cast<std::size_t>(n))
    throw FileError(std::string("truncated: need ") + std::to_string(n) + " bytes for " + what + ", " +
                        std::to_string(remaining()) + " left",
                    offset());
  std::uint64_t v = 0;
  for (int k = 0; k < n; ++k) v |= static_cast<std::uint64_t>(d_[p_ + k]) << (8 * k);
  p_ += n;
  return v;
}

double ByteReader::f64(const char* what) {
  const std::uint64_t u = u64(what);
  double v;
  std::memcpy(&v, &u, 8);
  return v;
}

std::span<const std::uint8_t> ByteReader::bytes(std::uint64_t n, const char* what) {
  if (n > remaining())
    throw FileError(std::string("truncated: ") + what + " needs " + std::to_string(n) + " bytes, " +
                        std::to_string(remaining()) + " left",
                    offset());
  auto s = d_.subspan(p_, static_cast<std::size_t>(n));
  p_ += static_cast<std::size_t>(n);
  return s;
}

std::string ByteReader::string(std::uint64_t n, const char* what) {
  const auto s = bytes(n, what);
  return std::string(reinterpret_cast<const char*>(s.data()), s.size());
}

const char* file_type_name(unsigned mode) {
  const auto m = static_cast<mode_t>(mode);
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a fifo";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

InputFile::InputFile(const std::string& path) : path_(path) {
  auto refuse = [&](const struct stat& st) {
    throw FileError(path + ": is " + file_type_name(st.st_mode) + ", not a regular file: refusing to read it");
  };
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw FileError(path + ": cannot open: " + errno_text());
  if (!S_ISREG(st.st_mode)) refuse(st);
  // O_NONBLOCK: a fifo put in its place since the stat must not wait for a writer.
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd_ < 0) throw FileError(path + ": cannot open: " + errno_text());
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    refuse(st);
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::vector<std::uint8_t> InputFile::head(std::uint64_t n) const {
  std::vector<std::uint8_t> out;
  read_append(out, 0, n < size_ ? n : size_);
  return out;
}

void InputFile::read_append(std::vector<std::uint8_t>& out, std::uint64_t offset, std::uint64_t n) const {
  if (offset > size_ || n > size_ - offset)
    throw FileError(path_ + ": cannot read " + std::to_string(n) + " bytes at byte " + std::to_string(offset) +
                    " of a " + std::to_string(size_) + "-byte file");
  const std::size_t at = out.size();
  out.resize(at + static_cast<std::size_t>(n));
  std::uint64_t got = 0;
  while (got < n) {
    const ssize_t r = ::pread(fd_, out.data() + at + got, static_cast<std::size_t>(n - got),
                              static_cast<off_t>(offset + got));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw FileError(path_ + ": read failed: " + errno_text(), offset + got);
    if (r == 0) throw FileError(path_ + ": the file shrank while it was read", offset + got);
    got += static_cast<std::uint64_t>(r);
  }
}

std::vector<std::uint8_t> InputFile::all(std::uint64_t max_bytes, const char* what) const {
  if (size_ > max_bytes)
    throw FileError(path_ + ": " + what + " of " + std::to_string(size_) + " bytes exceeds the limit of " +
                    std::to_string(max_bytes) + " bytes: refusing to read it");
  return head(size_);
}

std::uint64_t InputFile::hash() const {
  XXH3_state_t* st = XXH3_createState();
  XXH3_64bits_reset(st);
  std::vector<std::uint8_t> block;
  try {
    for (std::uint64_t at = 0; at < size_;) {
      const std::uint64_t n = size_ - at < (std::uint64_t{1} << 20) ? size_ - at : (std::uint64_t{1} << 20);
      block.clear();
      read_append(block, at, n);
      XXH3_64bits_update(st, block.data(), block.size());
      at += n;
    }
  } catch (...) {
    XXH3_freeState(st);
    throw;
  }
  const std::uint64_t h = XXH3_64bits_digest(st);
  XXH3_freeState(st);
  return h;
}

std::vector<std::uint8_t> read_file(const std::string& path, std::uint64_t max_bytes, const char* what) {
  return InputFile(path).all(max_bytes, what);
}

std::string read_text_file(const std::string& path, std::uint64_t max_bytes, const char* what) {
  const auto b = read_file(path, max_bytes, what);
  return std::string(b.begin(), b.end());
}

void fsync_parent_dir(const std::string& path) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // some file systems do not allow it; the rename is still atomic
  ::fsync(fd);
  ::close(fd);
}

FileKind file_kind(std::span<const std::uint8_t> bytes) {
  if (bytes.size() < 12) return FileKind::unknown;
  if (std::memcmp(bytes.data(), kCheckpointMagic, 12) == 0) return FileKind::checkpoint;
  if (std::memcmp(bytes.data(), kRecordMagic, 12) == 0) return FileKind::record;
  return FileKind::unknown;
}

void write_file_prefix(ByteWriter& h, const char (&magic)[12], std::uint32_t version, std::size_t header_size) {
  h.raw(magic, 12);
  h.u32(kEndianMarker);
  h.u32(version);
  h.u32(static_cast<std::uint32_t>(header_size));
  h.fixed_string(BRECCIA_VERSION_STRING, kLibVersionBytes);
}

namespace {

std::uint64_t u64_at(std::span<const std::uint8_t> b, std::size_t at) {
  std::uint64_t v = 0;
  for (int k = 0; k < 8; ++k) v |= std::uint64_t{b[at + k]} << (8 * k);
  return v;
}

/// Whether the n-byte header at the start of `b` ends with the XXH3 of its
/// other bytes (false when `b` is shorter).
bool sealed(std::span<const std::uint8_t> b, std::uint64_t n) {
  return n >= 32 && n <= b.size() && xxh3(b.first(static_cast<std::size_t>(n - 8))) == u64_at(b, n - 8);
}

/// Largest header size believed when looking for a newer version's header hash.
constexpr std::uint32_t kMaxHeaderSize = 4096;

}  // namespace

std::uint32_t check_file_prefix(std::span<const std::uint8_t> bytes, const char (&magic)[12], const char* kind,
                                std::uint32_t max_version, std::uint32_t header_size, std::uint64_t base,
                                bool verify) {
  const std::string k(kind);
  if (bytes.size() < 24)
    throw FileError("truncated: " + std::to_string(bytes.size()) + " bytes is too short for a " + k + " header",
                    base + bytes.size());
  if (std::memcmp(bytes.data(), magic, 12) != 0) {
    const FileKind fk = file_kind(bytes);
    if (fk == FileKind::checkpoint) throw FileError("this is a checkpoint (.brc), not a " + k, base);
    if (fk == FileKind::record) throw FileError("this is a run record (.brr), not a " + k, base);
    throw FileError("bad magic: not a breccia " + k, base);
  }
  ByteReader r(bytes.subspan(12), base + 12);
  // The marker comes before the version: a foreign-endian file would
  // otherwise be misreported as a future version.
  const std::uint32_t endian = r.u32("endianness marker");
  if (endian == kEndianMarkerSwapped)
    throw FileError(k + " was written in big-endian byte order; this library reads little-endian files only",
                    base + 12);
  const std::uint32_t version = r.u32("format version");
  const std::uint32_t hsize = r.u32("header size");
  // The header hash covers the version and size fields: a flipped bit there
  // is a damaged header, not a newer format. A newer format is one whose
  // header, of the size it announces, carries its own valid hash.
  if (verify && bytes.size() >= header_size && !sealed(bytes, header_size) &&
      !(version > max_version && hsize != header_size && hsize <= kMaxHeaderSize && sealed(bytes, hsize)))
    throw FileError(k + " header checksum mismatch (the header is damaged)", base + header_size - 8);
  if (endian != kEndianMarker) throw FileError("bad endianness marker " + hex64(endian), base + 12);
  if (version == 0) throw FileError("bad format version 0", base + 16);
  if (version > max_version) {
    std::string writer;
    if (bytes.size() >= 56) {
      for (std::size_t i = 24; i < 56 && bytes[i] >= 0x20 && bytes[i] < 0x7f; ++i) writer.push_back(char(bytes[i]));
    }
    throw FileError(k + " format version " + std::to_string(version) +
                        (writer.empty() ? std::string() : " (written by breccia " + writer + ")") +
                        " is newer than this library supports: breccia " BRECCIA_VERSION_STRING
                        " reads versions 1 to " + std::to_string(max_version),
                    base + 16);
  }
  if (hsize != header_size)
    throw FileError("bad " + k + " header size " + std::to_string(hsize) + " (format version " +
                        std::to_string(version) + " " + k + " headers are " + std::to_string(header_size) +
                        " bytes)",
                    base + 20);
  if (bytes.size() < header_size)
    throw FileError("truncated: " + std::to_string(bytes.size()) + " bytes is shorter than the " +
                        std::to_string(header_size) + "-byte " + k + " header",
                    base + bytes.size());
  return version;
}

std::uint64_t xxh3(std::span<const std::uint8_t> bytes) { return XXH3_64bits(bytes.data(), bytes.size()); }

std::string hex64(std::uint64_t v) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace breccia
