#include "format/checkpoint.hpp"

#include <cmath>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <xxhash.h>
#include <zstd.h>

#include "format/serialize.hpp"
#include "format/state_arrays.hpp"
#include "format/state_hash.hpp"

namespace breccia {

namespace {

constexpr int kZstdLevel = 3;  // zstd's default: fast, and the image is mostly doubles

struct ZstdCCtx {
  ZSTD_CCtx* p = ZSTD_createCCtx();
  ~ZstdCCtx() { ZSTD_freeCCtx(p); }
};
struct ZstdDCtx {
  ZSTD_DCtx* p = ZSTD_createDCtx();
  ~ZstdDCtx() { ZSTD_freeDCtx(p); }
};

std::string at(std::size_t i) {
  std::string s(1, '[');  // not "[" + ...: GCC 12 warns falsely (-Wrestrict) on that form
  s += std::to_string(i);
  s += ']';
  return s;
}

}  // namespace

std::uint64_t layout_hash() {
  static const std::uint64_t h = [] {
    const World empty;
    const StateArrays s = state_arrays(empty);
    XXH3_state_t* st = XXH3_createState();
    XXH3_64bits_reset(st);
    for (const ArrayView& a : s.arrays) {
      XXH3_64bits_update(st, a.name.data(), a.name.size());
      const std::uint8_t sep_type[2] = {0, static_cast<std::uint8_t>(a.type)};
      XXH3_64bits_update(st, sep_type, 2);
    }
    const std::uint64_t v = XXH3_64bits_digest(st);
    XXH3_freeState(st);
    return v;
  }();
  return h;
}

std::string validate_world(const World& w) {
  const Bodies& b = w.bodies;
  const std::size_t n = b.size();
  const auto nmat = static_cast<std::int64_t>(w.materials.size());
  auto same = [](std::size_t got, std::size_t want, const char* name) -> std::string {
    if (got == want) return {};
    return std::string(name) + " has " + std::to_string(got) + " elements, expected " + std::to_string(want);
  };
  std::string e;
// Every field of a list has the struct's length (state/fields.hpp).
#define BRECCIA_CHECK_LEN(T, name, hash, doc) \
  if (!(e = same(s.name.size(), want, BRECCIA_PREFIX #name)).empty()) return e;
#define BRECCIA_CHECK_LENGTHS(obj, LIST, count) \
  {                                                     \
    const auto& s = (obj);                              \
    const std::size_t want = (count);                   \
    LIST(BRECCIA_CHECK_LEN)                             \
  }
#define BRECCIA_PREFIX "bodies."
  BRECCIA_CHECK_LENGTHS(b, BRECCIA_BODIES_FIELDS, n)
#undef BRECCIA_PREFIX
  if (n > 0x7fffffffu) return "too many bodies";
  for (std::size_t i = 0; i < n; ++i) {
    if (b.material[i] < 0 || b.material[i] >= nmat) return "bodies.material" + at(i) + " out of range";
    if (b.base[i] < 0 || static_cast<std::size_t>(b.base[i]) >= n) return "bodies.base" + at(i) + " out of range";
    const std::int64_t v0 = b.vbegin[i], vc = b.vcount[i];
    if (v0 < 0 || vc < 3 || v0 + vc > static_cast<std::int64_t>(b.local.size()))
      return "bodies.vbegin/vcount" + at(i) + " outside the vertex array";
  }

  const Bonds& d = w.bonds;
  const std::size_t nb = d.size();
#define BRECCIA_PREFIX "bonds."
  BRECCIA_CHECK_LENGTHS(d, BRECCIA_BONDS_FIELDS, nb)
#undef BRECCIA_PREFIX
  const auto nbs = static_cast<std::int64_t>(w.bond_strengths.size());
  for (std::size_t k = 0; k < nb; ++k) {
    if (d.i[k] < 0 || d.j[k] < 0 || static_cast<std::size_t>(d.i[k]) >= n || static_cast<std::size_t>(d.j[k]) >= n ||
        d.i[k] == d.j[k])
      return "bonds.i/j" + at(k) + " out of range";
    if (d.base[k] < 0 || static_cast<std::size_t>(d.base[k]) >= n) return "bonds.base" + at(k) + " out of range";
    if (d.strength[k] < 0 || d.strength[k] >= nbs) return "bonds.strength" + at(k) + " out of range";
    if (d.mode[k] > 3) return "bonds.mode" + at(k) + " is not a break mode";
  }

  const Contacts& c = w.contacts;
  const std::size_t nc = c.size();
#define BRECCIA_PREFIX "contacts."
  BRECCIA_CHECK_LENGTHS(c, BRECCIA_CONTACTS_FIELDS, nc)
#undef BRECCIA_PREFIX
  for (std::size_t k = 0; k < nc; ++k) {
    if (k > 0 && !(c.key[k - 1] < c.key[k])) return "contacts.key" + at(k) + " not strictly increasing";
    if (c.key[k] != pair_key(c.i[k], c.j[k]) || c.i[k] < 0 || !(c.i[k] < c.j[k]) ||
        static_cast<std::size_t>(c.j[k]) >= n)
      return "contacts" + at(k) + ": bodies out of range or not matching the key";
  }

  const std::size_t nw = w.walls.size();
  const WallContacts& wc = w.wall_contacts;
  const std::size_t nwc = wc.size();
#define BRECCIA_PREFIX "wall_contacts."
  BRECCIA_CHECK_LENGTHS(wc, BRECCIA_WALL_CONTACTS_FIELDS, nwc)
#undef BRECCIA_PREFIX
#undef BRECCIA_CHECK_LENGTHS
#undef BRECCIA_CHECK_LEN
  for (std::size_t k = 0; k < nwc; ++k) {
    if (k > 0 && !(wc.key[k - 1] < wc.key[k])) return "wall_contacts.key" + at(k) + " not strictly increasing";
    if (wc.key[k] != pair_key(wc.wall[k], wc.body[k]) || wc.wall[k] < 0 || wc.body[k] < 0 ||
        static_cast<std::size_t>(wc.wall[k]) >= nw || static_cast<std::size_t>(wc.body[k]) >= n)
      return "wall_contacts" + at(k) + ": wall or body out of range or not matching the key";
  }
  for (std::size_t k = 0; k < nw; ++k) {
    const Wall& q = w.walls[k];
    if (static_cast<std::uint8_t>(q.mode) > 1) return "walls" + at(k) + ".mode is not a wall mode";
    if (q.material < 0 || q.material >= nmat) return "walls" + at(k) + ".material out of range";
    if (!std::isfinite(q.servo_integral) || q.servo_integral < 0.0)
      return "walls" + at(k) + ".servo_integral must be finite and >= 0 (1/s)";
    const auto nwi = static_cast<std::int32_t>(nw);
    if (q.span_a < -1 || q.span_a >= nwi || q.span_b < -1 || q.span_b >= nwi)
      return "walls" + at(k) + ".span_a/span_b out of range";
  }
  for (std::size_t k = 0; k < w.breaks.size(); ++k) {
    const BreakEvent& ev = w.breaks[k];
    if (static_cast<std::uint8_t>(ev.mode) > 3) return "breaks" + at(k) + ".mode is not a break mode";
  }
  if (std::string pe = physics_error(w.config); !pe.empty()) return "config." + pe;
  if (std::string re = run_options_error(w.config); !re.empty()) return "config." + re;
  if (w.step < 0) return "step is negative";
  // A non-finite number anywhere in the state is a diverged or corrupt run:
  // it is never written, and never read back as a valid state.
  for (const ArrayView& v : state_arrays(w).arrays) {
    if (v.type != ElemType::f64) continue;
    const auto* x = static_cast<const double*>(v.data);
    for (std::size_t k = 0; k < v.count; ++k)
      if (!std::isfinite(x[k]))
        return std::string(v.name) + at(k) + " is not finite (" + std::to_string(x[k]) + "): a diverged state";
  }
  return {};
}

void prepare_loaded_world(World& w) {
  w.bodies.world.assign(w.bodies.local.size(), Vec2{});
  w.bodies.transform_vertices(1);
  invalidate_caches(w);
  w.stats = StepStats{};
}

std::vector<std::uint8_t> encode_checkpoint(const World& w, std::string_view protocol_blob) {
  const std::string err = validate_world(w);
  if (!err.empty()) throw std::invalid_argument("cannot checkpoint an inconsistent world: " + err);
  VecOutBuf image;
  {
    std::ostream os(&image);
    cereal::PortableBinaryOutputArchive ar(os);
    ar(w);
    ar(cereal::make_size_tag(static_cast<cereal::size_type>(protocol_blob.size())));
    if (!protocol_blob.empty()) ar(cereal::binary_data(protocol_blob.data(), protocol_blob.size()));
    for (const Wall& q : w.walls) ar(q.servo_integral);  // format version 2
  }
  const std::vector<std::uint8_t>& payload = image.data;

  std::vector<std::uint8_t> out(kCheckpointHeaderSize + ZSTD_compressBound(payload.size()));
  ZstdCCtx cctx;
  ZSTD_CCtx_setParameter(cctx.p, ZSTD_c_compressionLevel, kZstdLevel);
  ZSTD_CCtx_setParameter(cctx.p, ZSTD_c_checksumFlag, 1);
  ZSTD_CCtx_setParameter(cctx.p, ZSTD_c_contentSizeFlag, 1);
  const std::size_t csize = ZSTD_compress2(cctx.p, out.data() + kCheckpointHeaderSize,
                                           out.size() - kCheckpointHeaderSize, payload.data(), payload.size());
  if (ZSTD_isError(csize)) throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(csize));
  out.resize(kCheckpointHeaderSize + csize);

  ByteWriter h;
  write_file_prefix(h, kCheckpointMagic, kCheckpointFormatVersion, kCheckpointHeaderSize);
  h.u64(layout_hash());
  h.u64(payload.size());
  h.u64(csize);
  h.u64(xxh3({out.data() + kCheckpointHeaderSize, csize}));
  h.u64(state_hash(w));
  h.i64(w.step);
  h.f64(w.time);
  h.u64(0);  // flags, reserved
  h.u64(xxh3(h.bytes));
  std::memcpy(out.data(), h.bytes.data(), kCheckpointHeaderSize);
  return out;
}

CheckpointInfo read_checkpoint_header(std::span<const std::uint8_t> bytes, std::uint64_t base,
                                      const DecodeOptions& opt) {
  CheckpointInfo info;
  // Magic, endianness, the header hash (when the header is there), version, header size.
  info.format_version = check_file_prefix(bytes, kCheckpointMagic, "checkpoint", kCheckpointFormatVersion,
                                          kCheckpointHeaderSize, base, opt.verify_checksums);
  ByteReader r(bytes, base);
  r.skip(24, "prefix");
  const auto ver = r.bytes(kLibVersionBytes, "library version");
  std::size_t len = 0;
  while (len < ver.size() && ver[len] != 0) {
    if (ver[len] < 0x20 || ver[len] >= 0x7f) throw FileError("library version is not printable text", base + 24 + len);
    ++len;
  }
  if (len == 0 || len == ver.size()) throw FileError("library version is empty or not NUL-terminated", base + 24);
  for (std::size_t k = len; k < ver.size(); ++k)
    if (ver[k] != 0) throw FileError("library version padding is not zero", base + 24 + k);
  info.library_version.assign(reinterpret_cast<const char*>(ver.data()), len);
  info.layout_hash = r.u64("layout hash");
  info.payload_size = r.u64("payload size");
  info.compressed_size = r.u64("compressed size");
  info.payload_hash = r.u64("payload hash");
  info.state_hash = r.u64("state hash");
  info.step = r.i64("step");
  info.time = r.f64("time");
  const std::uint64_t flags = r.u64("flags");

  if (info.layout_hash != layout_hash())
    throw FileError("state layout " + hex64(info.layout_hash) + " differs from this library's " +
                        hex64(layout_hash()) + " (written by breccia " + info.library_version +
                        " with a different set of state arrays)",
                    base + 56);
  if (flags != 0) throw FileError("unknown flags " + hex64(flags), base + 112);
  if (info.step < 0) throw FileError("negative step " + std::to_string(info.step), base + 96);
  if (info.payload_size > kMaxCheckpointPayload || info.payload_size == 0)
    throw FileError("payload size " + std::to_string(info.payload_size) + " outside (0, " +
                        std::to_string(kMaxCheckpointPayload) + "]",
                    base + 64);
  if (info.compressed_size > kMaxCheckpointCompressed || info.compressed_size == 0)
    throw FileError("compressed size " + std::to_string(info.compressed_size) + " outside (0, " +
                        std::to_string(kMaxCheckpointCompressed) + "]",
                    base + 72);
  return info;
}

void check_checkpoint_extent(const CheckpointInfo& info, std::uint64_t file_size, std::uint64_t base) {
  const std::uint64_t have = file_size - kCheckpointHeaderSize;
  if (info.compressed_size > have)
    throw FileError("truncated: the header announces a " + std::to_string(info.compressed_size) +
                        "-byte payload, only " + std::to_string(have) + " bytes follow",
                    base + file_size);
  if (info.compressed_size < have)
    throw FileError(std::to_string(have - info.compressed_size) + " unexpected bytes after the payload",
                    base + kCheckpointHeaderSize + info.compressed_size);
}

CheckpointInfo read_checkpoint_info(std::span<const std::uint8_t> bytes, std::uint64_t base, const DecodeOptions& opt) {
  CheckpointInfo info = read_checkpoint_header(bytes, base, opt);
  check_checkpoint_extent(info, bytes.size(), base);
  return info;
}

LoadedCheckpoint decode_checkpoint(std::span<const std::uint8_t> bytes, std::uint64_t base, const DecodeOptions& opt) {
  LoadedCheckpoint out;
  out.info = read_checkpoint_info(bytes, base, opt);
  const CheckpointInfo& info = out.info;
  const std::uint64_t pbase = base + kCheckpointHeaderSize;
  const auto frame = bytes.subspan(kCheckpointHeaderSize, static_cast<std::size_t>(info.compressed_size));
  if (opt.verify_checksums && xxh3(frame) != info.payload_hash)
    throw FileError("payload checksum mismatch (the compressed state is corrupt)", pbase);
  // The decompressed size must agree three ways before it is allocated.
  const unsigned long long fcs = ZSTD_getFrameContentSize(frame.data(), frame.size());
  if (fcs == ZSTD_CONTENTSIZE_ERROR || fcs == ZSTD_CONTENTSIZE_UNKNOWN)
    throw FileError("payload is not a zstd frame with a content size", pbase);
  if (fcs != info.payload_size)
    throw FileError("zstd frame holds " + std::to_string(fcs) + " bytes, header says " +
                        std::to_string(info.payload_size),
                    pbase);
  const std::size_t fsz = ZSTD_findFrameCompressedSize(frame.data(), frame.size());
  if (ZSTD_isError(fsz) || fsz != frame.size())
    throw FileError("payload is not exactly one zstd frame", pbase);
  std::vector<std::uint8_t> payload(static_cast<std::size_t>(info.payload_size));
  {
    ZstdDCtx dctx;
    const std::size_t got = ZSTD_decompressDCtx(dctx.p, payload.data(), payload.size(), frame.data(), frame.size());
    if (ZSTD_isError(got)) throw FileError(std::string("zstd: ") + ZSTD_getErrorName(got), pbase);
    if (got != payload.size())
      throw FileError("payload decompressed to " + std::to_string(got) + " bytes, expected " +
                          std::to_string(payload.size()),
                      pbase);
  }

  MemInBuf buf(reinterpret_cast<const char*>(payload.data()),
               reinterpret_cast<const char*>(payload.data() + payload.size()));
  try {
    std::istream is(&buf);
    CheckpointInput ar(is, buf);
    ar(out.world);
    cereal::size_type n = ser::load_count(ar, 1, "protocol blob");
    out.protocol_blob.resize(static_cast<std::size_t>(n));
    if (n) ar(cereal::binary_data(out.protocol_blob.data(), static_cast<std::size_t>(n)));
    if (info.format_version >= 2)
      for (Wall& q : out.world.walls) ar(q.servo_integral);
  } catch (const cereal::Exception& e) {
    throw FileError(std::string("corrupt state image at byte ") + std::to_string(buf.position()) +
                        " of the decompressed payload: " + e.what(),
                    pbase);
  }
  if (buf.remaining() != 0)
    throw FileError(std::to_string(buf.remaining()) + " unexpected bytes at the end of the decompressed payload",
                    pbase);
  const std::string err = validate_world(out.world);
  if (!err.empty()) throw FileError("inconsistent state: " + err, pbase);
  if (out.world.step != info.step || std::memcmp(&out.world.time, &info.time, sizeof(double)) != 0)
    throw FileError("state step/time disagree with the header", base + 96);
  if (opt.verify_checksums) {
    const std::uint64_t h = state_hash(out.world);
    if (h != info.state_hash)
      throw FileError("state hash " + hash_hex(h) + " of the loaded state differs from the recorded " +
                          hash_hex(info.state_hash),
                      base + 88);
  }
  prepare_loaded_world(out.world);
  return out;
}

void save_checkpoint(const std::string& path, const World& w, std::string_view protocol_blob) {
  const auto bytes = encode_checkpoint(w, protocol_blob);
  write_file_atomic(path, bytes);
}

std::vector<std::uint8_t> read_checkpoint_file(const InputFile& f) {
  try {
    // The header first: a file that is not a checkpoint is refused after at
    // most kHeaderReadBytes, and only the size the header announces is read.
    std::vector<std::uint8_t> bytes = f.head(kHeaderReadBytes);
    const CheckpointInfo info = read_checkpoint_header(bytes);
    check_checkpoint_extent(info, f.size(), 0);
    bytes.clear();
    f.read_append(bytes, 0, info.file_size());
    return bytes;
  } catch (const FileError& e) {
    if (e.detail().rfind(f.path() + ": ", 0) == 0) throw;
    throw e.with_prefix(f.path() + ": ");
  }
}

LoadedCheckpoint load_checkpoint(const InputFile& f) {
  const auto bytes = read_checkpoint_file(f);
  try {
    return decode_checkpoint(bytes);
  } catch (const FileError& e) {
    throw e.with_prefix(f.path() + ": ");
  }
}

LoadedCheckpoint load_checkpoint(const std::string& path) { return load_checkpoint(InputFile(path)); }

}  // namespace breccia
