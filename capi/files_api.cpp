// C API: checkpoints to files and to memory.
#include <cstdio>
#include <cstring>
#include <vector>

#include "internal.hpp"
#include "format/checkpoint.hpp"
#include "format/crush_blob.hpp"
#include "format/oedometer_blob.hpp"
#include "format/protocol_blob.hpp"
#include "protocol/assembly.hpp"

using namespace breccia;
using namespace breccia::capi;

namespace {

std::string path_arg(const char* path) {
  need(path, "path");
  if (path[0] == '\0') fail(BRC_INVALID_ARGUMENT, "path is empty");
  return path;
}

/// Installs a decoded checkpoint: only after it decoded and validated fully,
/// so a rejected image changes nothing.
void install(brc_world* h, LoadedCheckpoint&& lc, const std::vector<std::uint8_t>& image) {
  // A record's chunks go forward in steps: it cannot hold a jump back.
  if (h->recorder && !h->replaying && lc.world.step < h->world().step)
    fail(BRC_STATE_ERROR, "cannot load a checkpoint of step " + std::to_string(lc.world.step) +
                              " while recording at step " + std::to_string(h->world().step) +
                              " (a record only goes forward; stop it first)");
  // A protocol checkpoint may be loaded while recording: its replay makes the
  // same protocol world, whose boundary (World::boundary) the test sets up.
  install_world(h, std::move(lc.world), lc.protocol_blob);
  journal(h, Call("brc_world_load_checkpoint_buffer").array(image.data(), static_cast<std::int64_t>(image.size())),
          true);
}

}  // namespace

namespace breccia::capi {

std::string protocol_blob(const brc_world* h) {
  if (h->crush) return encode_crush({h->crush->spec(), h->crush->state()});
  if (h->oedo) return encode_oedometer({h->oedo->spec(), h->oedo->state()});
  if (!h->test) return {};
  return encode_protocol({h->test->spec(), h->test->state(), h->shear});
}

namespace {

// The tag of a blob this API cannot drive, printable.
std::string blob_tag(const std::string& blob) {
  std::string t;
  for (std::size_t k = 0; k < 4 && k < blob.size(); ++k) {
    const auto c = static_cast<unsigned char>(blob[k]);
    char e[8];
    std::snprintf(e, sizeof e, c >= 0x20 && c < 0x7f ? "%c" : "\\x%02x", c);
    t += e;
  }
  return t;
}

// A crush's blob and the world it comes with; throws FileError (nothing
// changed) for one whose spec or state does not fit (CrushTest checks them).
void install_crush_blob(brc_world* h, World&& w, const std::string& blob) {
  const CrushImage c = decode_crush(blob);
  std::unique_ptr<CrushTest> t;
  try {
    t = std::make_unique<CrushTest>(c.spec, std::move(w), c.state);
  } catch (const std::invalid_argument& e) {
    throw FileError(std::string("crush blob: ") + e.what());
  }
  install_crush(h, std::move(t));
}

// An oedometer's blob and the world it comes with, as install_crush_blob
// (OedometerTest checks that the state fits: four walls, sieves, stages).
void install_oedometer_blob(brc_world* h, World&& w, const std::string& blob) {
  OedometerImage c = decode_oedometer(blob);
  std::unique_ptr<OedometerTest> t;
  try {
    t = std::make_unique<OedometerTest>(c.spec, std::move(w), c.state);
  } catch (const std::invalid_argument& e) {
    throw FileError(std::string("oedometer blob: ") + e.what());
  }
  install_oedometer(h, std::move(t));
}

}  // namespace

void install_world(brc_world* h, World&& w, const std::string& blob) {
  if (blob.empty()) {
    h->w = std::move(w);
    h->test.reset();
    h->crush.reset();
    h->oedo.reset();
    h->failed.clear();
    return;
  }
  if (is_crush_blob(blob)) return install_crush_blob(h, std::move(w), blob);
  if (is_oedometer_blob(blob)) return install_oedometer_blob(h, std::move(w), blob);
  if (blob.compare(0, 4, "BIAX") != 0)
    throw FileError("protocol blob: the state of a test tagged '" + blob_tag(blob) +
                    "', which this library's C API cannot drive (it drives biaxial tests, crushes and oedometers)");
  ProtocolImage p = decode_protocol(blob);  // throws FileError before anything changes
  // The blob's indices must fit the world it comes with: a crafted file must
  // not make the controllers read out of bounds.
  const FlexibleBoundary& fb = p.state.flex;
  const auto nb = static_cast<std::int64_t>(w.bodies.size());
  const auto nv = static_cast<std::int64_t>(w.bodies.vertex_count());
  if (fb.vertex.size() != fb.body.size() || fb.sectors < 0 || fb.sectors > (1 << 20))
    throw FileError("protocol blob: inconsistent flexible boundary");
  for (std::size_t k = 0; k < fb.body.size(); ++k)
    if (fb.body[k] < 0 || fb.body[k] >= nb || fb.vertex[k] < 0 || fb.vertex[k] >= nv)
      throw FileError("protocol blob: perimeter entry " + std::to_string(k) + " names a body or vertex the world "
                      "does not have");
  for (std::size_t k = 0; k < fb.prev_body.size(); ++k)
    if (fb.prev_body[k] < 0 || fb.prev_body[k] >= nb)
      throw FileError("protocol blob: fading perimeter entry " + std::to_string(k) + " names a body the world does "
                      "not have");
  try {
    validate_spec(p.spec);
  } catch (const std::invalid_argument& e) {
    throw FileError(std::string("protocol blob: ") + e.what());
  }
  if (p.spec.boundary.kind == BoundaryKind::walls && w.walls.size() < 4)
    throw FileError("protocol blob: a walls boundary without its four walls");
  h->test = std::make_unique<BiaxialTest>(p.spec, std::move(w), p.state);
  h->crush.reset();
  h->oedo.reset();
  h->shear = p.shear;
  h->w = World{};
  h->dt_checked = false;
  h->failed.clear();
}

}  // namespace breccia::capi

extern "C" {

brc_status brc_world_save_checkpoint(const brc_world* world, const char* path) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    const std::string p = path_arg(path);
    refuse_if_failed(h, "save a checkpoint");
    save_checkpoint(p, h->world(), protocol_blob(h));
  });
}

brc_status brc_world_load_checkpoint(brc_world* world, const char* path) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    const std::string p = path_arg(path);
    const std::vector<std::uint8_t> bytes = read_checkpoint_file(InputFile(p));
    LoadedCheckpoint lc;
    try {
      lc = decode_checkpoint(bytes);
    } catch (const FileError& e) {
      throw e.with_prefix(p + ": ");
    }
    install(h, std::move(lc), bytes);
  });
}

brc_status brc_world_save_checkpoint_buffer(const brc_world* world, uint8_t* buffer, int64_t capacity,
                                            int64_t* size) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    need(size, "size");
    if (capacity < 0) fail(BRC_INVALID_ARGUMENT, "capacity must be >= 0 (got " + std::to_string(capacity) + ")");
    refuse_if_failed(h, "save a checkpoint");
    const std::vector<std::uint8_t> image = encode_checkpoint(h->world(), protocol_blob(h));
    *size = static_cast<int64_t>(image.size());
    if (!buffer) return;
    if (capacity < *size)
      fail(BRC_BUFFER_TOO_SMALL, "capacity " + std::to_string(capacity) + " < the image's " + std::to_string(*size) +
                                     " bytes (the required size is in *size)");
    std::memcpy(buffer, image.data(), image.size());
  });
}

brc_status brc_world_load_checkpoint_buffer(brc_world* world, const uint8_t* buffer, int64_t size) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    need(buffer, "buffer");
    if (size < 0) fail(BRC_INVALID_ARGUMENT, "size must be >= 0 (got " + std::to_string(size) + ")");
    const std::vector<std::uint8_t> bytes(buffer, buffer + size);
    install(h, decode_checkpoint(bytes), bytes);
  });
}

}  // extern "C"
