#include "format/record.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <xxhash.h>

#include "format/safe_write.hpp"
#include "format/state_arrays.hpp"

#include <unistd.h>

namespace breccia {

namespace {

std::string errno_text() { return std::strerror(errno); }

/// The chunk checksum covers the first 24 header bytes and the payload, so a
/// flipped type, step or length is caught as surely as a flipped payload byte.
std::uint64_t chunk_hash(std::span<const std::uint8_t> head24, std::span<const std::uint8_t> payload) {
  XXH3_state_t* st = XXH3_createState();
  XXH3_64bits_reset(st);
  XXH3_64bits_update(st, head24.data(), head24.size());
  if (!payload.empty()) XXH3_64bits_update(st, payload.data(), payload.size());
  const std::uint64_t h = XXH3_64bits_digest(st);
  XXH3_freeState(st);
  return h;
}

bool known_type(std::uint32_t t) { return t >= 1 && t <= 4; }

/// A hash chunk's payload for `w` (also the final hash of an end chunk).
std::vector<std::uint8_t> hash_payload_of(const World& w) {
  const auto arrays = array_hashes(w);
  std::vector<std::uint64_t> v;
  v.reserve(arrays.size());
  for (const auto& a : arrays) v.push_back(a.hash);
  // Same combination as state_hash(), without hashing the state twice.
  const std::uint64_t h = XXH3_64bits(v.data(), v.size() * sizeof(std::uint64_t));
  return encode_hash_payload(h, arrays);
}

}  // namespace

const char* chunk_type_name(ChunkType t) {
  switch (t) {
    case ChunkType::checkpoint: return "checkpoint";
    case ChunkType::call: return "call";
    case ChunkType::hash: return "hash";
    case ChunkType::end: return "end";
  }
  return "unknown";
}

std::vector<std::uint8_t> encode_call_payload(std::string_view name, std::string_view args) {
  if (name.empty() || name.size() > kMaxCallNameBytes)
    throw std::invalid_argument("call name must have 1 to 255 bytes");
  for (const char ch : name)
    if (ch < 0x21 || ch > 0x7e) throw std::invalid_argument("call name must be printable ASCII without spaces");
  ByteWriter w;
  w.u16(static_cast<std::uint16_t>(name.size()));
  w.raw(name);
  w.u64(args.size());
  w.raw(args);
  return std::move(w.bytes);
}

std::vector<std::uint8_t> encode_hash_payload(std::uint64_t state_hash, const std::vector<NamedHash>& arrays) {
  // Names are not repeated in every chunk: the layout hash identifies the
  // canonical list (format/state_arrays.hpp) they come from.
  ByteWriter w;
  w.u64(state_hash);
  w.u64(layout_hash());
  w.u32(static_cast<std::uint32_t>(arrays.size()));
  for (const NamedHash& a : arrays) w.u64(a.hash);
  return std::move(w.bytes);
}

const std::vector<std::string>& state_array_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    const World empty;
    for (const ArrayView& a : state_arrays(empty).arrays) v.emplace_back(a.name);
    return v;
  }();
  return names;
}

// ---- writer -------------------------------------------------------------------

RecordWriter::RecordWriter(const std::string& path, const World& w, std::int64_t hash_every,
                           std::int64_t checkpoint_every, std::string_view protocol_blob)
    : path_(path),
      hash_every_(hash_every > 0 ? hash_every : 0),
      checkpoint_every_(checkpoint_every > 0 ? checkpoint_every : 0),
      step_(w.step),
      last_hash_(w.step),
      last_ckpt_(w.step) {
  // Encode first: an inconsistent world fails before the file is touched.
  const auto initial = encode_checkpoint(w, protocol_blob);
  fd_ = open_stream_target(path);
  ByteWriter h;
  write_file_prefix(h, kRecordMagic, kRecordFormatVersion, kRecordHeaderSize);
  h.i64(hash_every_);
  h.i64(checkpoint_every_);
  h.u64(xxh3(h.bytes));
  if (!write_all(fd_, h.bytes.data(), h.bytes.size())) {
    const std::string e = errno_text();
    ::close(fd_);
    fd_ = -1;
    throw FileError(path + ": write failed: " + e);
  }
  offset_ = h.bytes.size();
  try {
    write_chunk(ChunkType::checkpoint, w.step, initial, true);
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
  fsync_parent_dir(path);
}

RecordWriter::~RecordWriter() {
  // No end chunk: without the final state there is no hash to close with, and
  // an end chunk without one would vouch for steps that no hash covers.
  if (fd_ >= 0) ::close(fd_);
}

void RecordWriter::write_chunk(ChunkType type, std::int64_t step, std::span<const std::uint8_t> payload, bool sync) {
  if (fd_ < 0) throw FileError(path_ + ": record is closed");
  // The reader refuses steps that go backwards, so refuse to write them.
  if (step < last_chunk_step_)
    throw std::invalid_argument("record chunk at step " + std::to_string(step) + " after one at step " +
                                std::to_string(last_chunk_step_));
  ByteWriter h;
  h.u32(static_cast<std::uint32_t>(type));
  h.u32(0);
  h.i64(step);
  h.u64(payload.size());
  h.u64(chunk_hash(h.bytes, payload));
  // Unbuffered: one chunk at a time reaches the kernel, so a killed process
  // loses at most the chunk in flight, and the reader stops cleanly before it.
  const bool ok = write_all(fd_, h.bytes.data(), h.bytes.size()) &&
                  (payload.empty() || write_all(fd_, payload.data(), payload.size())) && (!sync || ::fsync(fd_) == 0);
  if (!ok) throw FileError(path_ + ": write failed: " + errno_text(), offset_);
  offset_ += h.bytes.size() + payload.size();
  last_chunk_step_ = step;
  ++chunks_;
  if (type == ChunkType::checkpoint) ++checkpoints_;
}

void RecordWriter::record_call(std::string_view name, std::string_view args) { record_call(step_, name, args); }

void RecordWriter::record_call(std::int64_t step, std::string_view name, std::string_view args) {
  const auto p = encode_call_payload(name, args);
  write_chunk(ChunkType::call, step, p, false);
  if (step > step_) step_ = step;
}

void RecordWriter::write_hash(const World& w) {
  write_chunk(ChunkType::hash, w.step, hash_payload_of(w), false);
  last_hash_ = w.step;
  step_ = w.step;
}

void RecordWriter::write_checkpoint(const World& w, std::string_view protocol_blob) {
  write_chunk(ChunkType::checkpoint, w.step, encode_checkpoint(w, protocol_blob), true);
  last_ckpt_ = w.step;
  step_ = w.step;
}

void RecordWriter::after_step(const World& w, std::string_view protocol_blob) {
  step_ = w.step;
  // "Crossed a multiple since the last one", so that batches of steps work too.
  if (hash_every_ > 0 && w.step / hash_every_ > last_hash_ / hash_every_) write_hash(w);
  if (checkpoint_every_ > 0 && w.step / checkpoint_every_ > last_ckpt_ / checkpoint_every_)
    write_checkpoint(w, protocol_blob);
}

void RecordWriter::close(const World& w) {
  if (fd_ < 0) return;
  const int fd = fd_;
  try {
    // The final hash: the steps and calls since the last hash chunk are covered.
    write_chunk(ChunkType::end, w.step, hash_payload_of(w), true);
  } catch (...) {
    fd_ = -1;
    ::close(fd);
    throw;
  }
  fd_ = -1;
  if (::close(fd) != 0) throw FileError(path_ + ": close failed: " + errno_text());
}

// ---- reader -------------------------------------------------------------------

RecordReader::RecordReader(const std::string& path) : RecordReader(InputFile(path)) {}

RecordReader::RecordReader(const InputFile& f) : name_(f.path()), size_(f.size()) {
  try {
    scan(&f);
  } catch (const FileError& e) {
    if (e.detail().rfind(name_ + ": ", 0) == 0) throw;
    throw e.with_prefix(name_ + ": ");
  }
}

RecordReader::RecordReader(std::vector<std::uint8_t> bytes, std::string name)
    : name_(std::move(name)), bytes_(std::move(bytes)), size_(bytes_.size()) {
  try {
    scan(nullptr);
  } catch (const FileError& e) {
    throw e.with_prefix(name_ + ": ");
  }
}

namespace {

/// Bytes of a payload that say how long it is: a checkpoint's header, a
/// call's name and argument lengths, a hash chunk's array count.
std::uint64_t payload_head(ChunkType t) {
  switch (t) {
    case ChunkType::checkpoint: return kCheckpointHeaderSize;
    case ChunkType::call: return 2 + kMaxCallNameBytes + 8;
    case ChunkType::hash: return 20;
    case ChunkType::end: return 20;
  }
  return 0;
}

/// A chunk whose header is contradicted by its payload's first bytes is read
/// whole (to tell a forgery from damage by its checksum) only up to this size.
constexpr std::uint64_t kSmallChunkBytes = std::uint64_t{1} << 20;

/// Empty when a payload of `len` bytes is as long as its first bytes `head`
/// say, else why not: so that a damaged length is refused before the bytes
/// it announces are read.
std::string length_error(ChunkType t, std::span<const std::uint8_t> head, std::uint64_t len) {
  std::uint64_t want = 0;
  if (t == ChunkType::checkpoint) {
    try {
      want = read_checkpoint_header(head).file_size();
    } catch (const FileError& e) {
      return std::string("embedded checkpoint: ") + e.what();
    }
  } else if (t == ChunkType::call && head.size() >= 2) {
    const std::uint64_t n = head[0] | (std::uint64_t{head[1]} << 8);
    if (head.size() < 2 + n + 8) return {};  // too short to say: the checksum decides
    std::uint64_t na = 0;
    for (int k = 0; k < 8; ++k) na |= std::uint64_t{head[2 + n + k]} << (8 * k);
    if (na > len)
      return "call chunk of " + std::to_string(len) + " bytes whose arguments alone have " + std::to_string(na);
    want = 2 + n + 8 + na;
  } else if ((t == ChunkType::hash || (t == ChunkType::end && len > 0)) && head.size() >= 20) {
    // (a version 3 end chunk holds the final hash in a hash chunk's payload)
    std::uint64_t n = 0;
    for (int k = 0; k < 4; ++k) n |= std::uint64_t{head[16 + k]} << (8 * k);
    want = 20 + 8 * n;
  } else {
    want = t == ChunkType::end ? 0 : len;
  }
  if (want == len) return {};
  return std::string(chunk_type_name(t)) + " chunk of " + std::to_string(len) + " bytes whose payload says " +
         std::to_string(want) + " bytes";
}

}  // namespace

void RecordReader::fetch(const InputFile* f, std::uint64_t end) {
  if (f && end > bytes_.size()) f->read_append(bytes_, bytes_.size(), end - bytes_.size());
}

void RecordReader::scan(const InputFile* f) {
  // bytes_ holds the file's first bytes_.size() bytes; from `f`, only what
  // the header, then each chunk's header, says comes next is read.
  fetch(f, size_ < kHeaderReadBytes ? size_ : kHeaderReadBytes);
  header_.format_version = check_file_prefix(bytes_, kRecordMagic, "run record", kRecordFormatVersion,
                                             kRecordHeaderSize, 0);
  ByteReader r(bytes_);
  r.skip(24, "prefix");
  const auto ver = r.bytes(kLibVersionBytes, "library version");
  for (std::size_t k = 0; k < ver.size() && ver[k] != 0; ++k) header_.library_version.push_back(char(ver[k]));
  header_.hash_every = r.i64("hash_every");
  header_.checkpoint_every = r.i64("checkpoint_every");
  if (header_.hash_every < 0 || header_.checkpoint_every < 0)
    throw FileError("negative hash/checkpoint interval in the record header", 56);

  valid_end_ = kRecordHeaderSize;
  while (valid_end_ < size_) {
    const std::string why = complete_ ? std::to_string(size_ - valid_end_) + " bytes after the end chunk"
                                      : scan_chunk(f, valid_end_);
    if (!why.empty()) {
      tail_error_ = why + " (at byte " + std::to_string(valid_end_) + ")";
      return;
    }
  }
}

std::string RecordReader::scan_chunk(const InputFile* f, std::uint64_t off) {
  const std::uint64_t left = size_ - off;
  if (left < kChunkHeaderSize)
    return "truncated chunk header: " + std::to_string(left) + " of " + std::to_string(kChunkHeaderSize) + " bytes";
  fetch(f, off + kChunkHeaderSize);
  ByteReader c(std::span<const std::uint8_t>(bytes_).subspan(off, kChunkHeaderSize), off);
  const std::uint32_t type = c.u32("chunk type");
  const std::uint32_t reserved = c.u32("chunk reserved");
  const std::int64_t step = c.i64("chunk step");
  const std::uint64_t len = c.u64("chunk length");
  const std::uint64_t hash = c.u64("chunk hash");
  // Either a cut-off write or a corrupt length; the checksum cannot tell
  // which without the bytes, and nothing beyond can be trusted anyway.
  if (len > left - kChunkHeaderSize)
    return "truncated or corrupt chunk: length " + std::to_string(len) + " but only " +
           std::to_string(left - kChunkHeaderSize) + " bytes follow the chunk header";
  auto checksum_ok = [&] {
    const std::span<const std::uint8_t> all(bytes_);
    return chunk_hash(all.subspan(off, 24), all.subspan(off + kChunkHeaderSize, len)) == hash;
  };
  // A whole chunk whose checksum matches but that breaks a rule: no crash
  // writes one, so the record is corrupt (or forged), not merely cut off.
  auto corrupt = [&](const std::string& why) {
    tail_corrupt_ = true;
    return why;
  };
  // A chunk header whose type or length its payload contradicts is refused
  // before the bytes it announces are read; they are read (to tell a damaged
  // chunk from a forged one) only when they are few.
  const auto ct = static_cast<ChunkType>(type);
  std::string why = !known_type(type) || reserved != 0 ? "unknown chunk type " + std::to_string(type) : "";
  if (why.empty()) {
    const std::uint64_t head_len = std::min(len, payload_head(ct));
    fetch(f, off + kChunkHeaderSize + head_len);
    why = length_error(ct, std::span<const std::uint8_t>(bytes_).subspan(off + kChunkHeaderSize, head_len), len);
  }
  if (!why.empty()) {
    if (len > kSmallChunkBytes) return why + " (a damaged chunk header)";
    fetch(f, off + kChunkHeaderSize + len);
    return checksum_ok() ? corrupt(why) : "chunk checksum mismatch";
  }
  fetch(f, off + kChunkHeaderSize + len);
  if (!checksum_ok()) return "chunk checksum mismatch";
  const std::int64_t last_step = chunks_.empty() ? -1 : chunks_.back().step;
  if (step < 0 || step < last_step) return corrupt("chunk step " + std::to_string(step) + " goes backwards");
  if (chunks_.empty() && ct != ChunkType::checkpoint) return corrupt("the first chunk is not the initial checkpoint");
  const bool final_hash = header_.format_version >= kRecordFinalHashVersion;
  if (ct == ChunkType::end && (len > 0) != final_hash)
    return corrupt(final_hash ? "the end chunk carries no final state hash (a version " +
                                    std::to_string(header_.format_version) + " record's must)"
                              : "the end chunk of a version " + std::to_string(header_.format_version) +
                                    " record is not empty");
  chunks_.push_back({ct, step, off, off + kChunkHeaderSize, len});
  if (ct == ChunkType::end) complete_ = true;
  valid_end_ = off + kChunkHeaderSize + len;
  return {};
}

std::vector<std::size_t> RecordReader::checkpoint_chunks() const {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < chunks_.size(); ++k)
    if (chunks_[k].type == ChunkType::checkpoint) out.push_back(k);
  return out;
}

std::span<const std::uint8_t> RecordReader::payload(const ChunkRef& c) const {
  return std::span<const std::uint8_t>(bytes_).subspan(c.payload_offset, c.length);
}

CallChunk RecordReader::call(const ChunkRef& c) const {
  if (c.type != ChunkType::call) throw std::invalid_argument("not a call chunk");
  ByteReader r(payload(c), c.payload_offset);
  CallChunk out;
  out.step = c.step;
  out.format_version = header_.format_version;
  try {
    const std::uint16_t n = r.u16("call name length");
    if (n == 0 || n > kMaxCallNameBytes) throw FileError("bad call name length " + std::to_string(n), r.offset() - 2);
    out.name = r.string(n, "call name");
    const std::uint64_t na = r.u64("call args length");
    out.args = r.string(na, "call args");
    if (r.remaining() != 0) throw FileError("unexpected bytes after the call arguments", r.offset());
  } catch (const FileError& e) {
    throw e.with_prefix(name_ + ": ");
  }
  return out;
}

HashChunk RecordReader::hash(const ChunkRef& c) const {
  if (c.type != ChunkType::hash && !(c.type == ChunkType::end && c.length > 0))
    throw std::invalid_argument("not a hash chunk");
  ByteReader r(payload(c), c.payload_offset);
  HashChunk out;
  out.step = c.step;
  try {
    out.state_hash = r.u64("state hash");
    const std::uint64_t layout = r.u64("layout hash");
    out.layout = layout;
    const std::uint32_t n = r.u32("array count");
    if (n > r.remaining() / 8) throw FileError("array count " + std::to_string(n) + " too large", r.offset() - 4);
    const auto& names = state_array_names();
    const bool named = layout == layout_hash() && n == names.size();
    out.arrays.reserve(n);
    for (std::uint32_t k = 0; k < n; ++k)
      out.arrays.push_back({named ? names[k] : "array#" + std::to_string(k), r.u64("array hash")});
    if (r.remaining() != 0) throw FileError("unexpected bytes after the array hashes", r.offset());
  } catch (const FileError& e) {
    throw e.with_prefix(name_ + ": ");
  }
  return out;
}

CheckpointInfo RecordReader::checkpoint_info(const ChunkRef& c) const {
  if (c.type != ChunkType::checkpoint) throw std::invalid_argument("not a checkpoint chunk");
  try {
    return read_checkpoint_info(payload(c), c.payload_offset);
  } catch (const FileError& e) {
    throw e.with_prefix(name_ + ": embedded checkpoint: ");
  }
}

LoadedCheckpoint RecordReader::checkpoint(const ChunkRef& c) const {
  if (c.type != ChunkType::checkpoint) throw std::invalid_argument("not a checkpoint chunk");
  try {
    LoadedCheckpoint out = decode_checkpoint(payload(c), c.payload_offset);
    if (out.world.step != c.step) throw FileError("embedded checkpoint step differs from its chunk's", c.offset);
    return out;
  } catch (const FileError& e) {
    throw e.with_prefix(name_ + ": embedded checkpoint: ");
  }
}

LoadedCheckpoint load_any_state(const std::string& path) {
  const InputFile f(path);
  if (file_kind(f.head(12)) == FileKind::record) {
    const RecordReader r(f);
    const auto ck = r.checkpoint_chunks();
    if (ck.empty()) throw FileError(path + ": record holds no complete checkpoint");
    return r.checkpoint(r.chunks()[ck.back()]);
  }
  return load_checkpoint(f);
}

}  // namespace breccia
