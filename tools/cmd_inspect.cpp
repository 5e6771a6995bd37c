// breccia inspect FILE [--json] [--chunks]: what a checkpoint or run record holds.
// A checkpoint is fully decoded (so inspect doubles as a validity check); a
// record is scanned chunk by chunk and reports where a damaged tail starts.
// Exit status 0 for a valid checkpoint or a complete record; 1 for a record
// that is not whole (not closed, a damaged tail, or no chunk at all).
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "io/checkpoint.hpp"
#include "io/protocol_blob.hpp"
#include "io/record.hpp"
#include "io/state_hash.hpp"

namespace breccia::cli {
namespace {

std::string json_str(std::string_view s) {
  std::string o = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      o += '\\';
      o += ch;
    } else if (c < 0x20 || c >= 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += ch;
    }
  }
  return o + "\"";
}

std::string json_num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

struct Counts {
  std::size_t bodies = 0, bonds = 0, intact = 0, contacts = 0, wall_contacts = 0, walls = 0, breaks = 0;
};
Counts count(const World& w) {
  Counts c;
  c.bodies = w.bodies.size();
  c.bonds = w.bonds.size();
  for (std::size_t k = 0; k < w.bonds.size(); ++k) c.intact += w.bonds.intact(k);
  c.contacts = w.contacts.size();
  c.wall_contacts = w.wall_contacts.size();
  c.walls = w.walls.size();
  c.breaks = w.breaks.size();
  return c;
}

/// The protocol's view of its blob (empty when there is none or it is not the
/// biaxial test's).
std::string protocol_stage(const std::string& blob) {
  if (blob.empty()) return {};
  try {
    return stage_name(decode_protocol(blob).state.stage);
  } catch (const std::exception&) {
    return {};
  }
}

std::string counts_json(const Counts& c) {
  char b[512];
  std::snprintf(b, sizeof b,
                "{\"bodies\": %zu, \"bonds\": %zu, \"bonds_intact\": %zu, \"bonds_broken\": %zu, \"contacts\": %zu, "
                "\"wall_contacts\": %zu, \"walls\": %zu, \"breaks\": %zu}",
                c.bodies, c.bonds, c.intact, c.bonds - c.intact, c.contacts, c.wall_contacts, c.walls, c.breaks);
  return b;
}

void print_counts(const Counts& c) {
  std::printf("bodies:          %zu\n", c.bodies);
  std::printf("bonds:           %zu (intact %zu, broken %zu)\n", c.bonds, c.intact, c.bonds - c.intact);
  std::printf("contacts:        %zu (+ %zu with walls)\n", c.contacts, c.wall_contacts);
  std::printf("walls:           %zu\n", c.walls);
  std::printf("break events:    %zu\n", c.breaks);
}

int inspect_checkpoint(const std::string& path, const std::vector<std::uint8_t>& bytes, bool json) {
  LoadedCheckpoint c;
  try {
    c = decode_checkpoint(bytes);
  } catch (const FileError& e) {
    throw e.with_prefix(path + ": ");
  }
  const std::uint64_t file_size = bytes.size();
  const CheckpointInfo& i = c.info;
  const Counts n = count(c.world);
  const std::string stage = protocol_stage(c.protocol_blob);
  if (json) {
    std::printf("{\"file\": %s, \"kind\": \"checkpoint\", \"format_version\": %u, \"library_version\": %s, "
                "\"layout_hash\": \"%s\", \"step\": %" PRId64 ", \"time\": %s, \"state_hash\": \"%s\", "
                "\"protocol_hash\": %s, \"stage\": %s, \"counts\": %s, \"sizes\": {\"file\": %" PRIu64 ", \"payload\": %" PRIu64
                ", \"compressed\": %" PRIu64 ", \"protocol_blob\": %zu}}\n",
                json_str(path).c_str(), i.format_version, json_str(i.library_version).c_str(),
                hex64(i.layout_hash).c_str(), i.step, json_num(i.time).c_str(), hash_hex(i.state_hash).c_str(),
                c.protocol_blob.empty() ? "null" : json_str(hash_hex(protocol_hash(c.protocol_blob))).c_str(),
                stage.empty() ? "null" : json_str(stage).c_str(), counts_json(n).c_str(), file_size, i.payload_size,
                i.compressed_size, c.protocol_blob.size());
    return 0;
  }
  std::printf("file:            %s (checkpoint, %" PRIu64 " bytes)\n", path.c_str(), file_size);
  std::printf("format version:  %u (written by breccia %s)\n", i.format_version, i.library_version.c_str());
  std::printf("layout hash:     %s\n", hex64(i.layout_hash).c_str());
  std::printf("step:            %" PRId64 "\n", i.step);
  std::printf("time:            %.17g s\n", i.time);
  if (!stage.empty()) std::printf("stage:           %s\n", stage.c_str());
  print_counts(n);
  std::printf("state hash:      %s\n", hash_hex(i.state_hash).c_str());
  std::printf("payload:         %" PRIu64 " bytes, %" PRIu64 " compressed (%.1fx)\n", i.payload_size,
              i.compressed_size, static_cast<double>(i.payload_size) / static_cast<double>(i.compressed_size));
  std::printf("protocol blob:   %zu bytes\n", c.protocol_blob.size());
  // The state hash covers the World; the protocol hash the test driving it.
  if (!c.protocol_blob.empty())
    std::printf("protocol hash:   %s\n", hash_hex(protocol_hash(c.protocol_blob)).c_str());
  return 0;
}

int inspect_record(const std::string& path, std::vector<std::uint8_t> bytes, bool json, bool all_chunks) {
  const RecordReader r(std::move(bytes), path);
  const auto& chunks = r.chunks();
  std::size_t by_type[5] = {};
  for (const auto& c : chunks) ++by_type[static_cast<std::uint32_t>(c.type)];
  const auto cks = r.checkpoint_chunks();
  // The latest state the record holds in full.
  LoadedCheckpoint last;
  bool have_last = false;
  if (!cks.empty()) {
    last = r.checkpoint(chunks[cks.back()]);
    have_last = true;
  }
  const std::int64_t last_step = chunks.empty() ? 0 : chunks.back().step;
  if (json) {
    std::string s = "{\"file\": " + json_str(path) + ", \"kind\": \"record\", \"format_version\": " +
                    std::to_string(r.header().format_version) + ", \"library_version\": " +
                    json_str(r.header().library_version) + ", \"hash_every\": " +
                    std::to_string(r.header().hash_every) + ", \"checkpoint_every\": " +
                    std::to_string(r.header().checkpoint_every) + ", \"complete\": " +
                    (r.complete() ? "true" : "false") + ", \"tail_error\": " +
                    (r.tail_error().empty() ? std::string("null") : json_str(r.tail_error())) +
                    ", \"valid_end\": " + std::to_string(r.valid_end()) + ", \"file_size\": " +
                    std::to_string(r.file_size()) + ", \"last_step\": " + std::to_string(last_step);
    if (have_last) {
      s += ", \"step\": " + std::to_string(last.info.step) + ", \"time\": " + json_num(last.info.time) +
           ", \"state_hash\": \"" + hash_hex(last.info.state_hash) + "\", \"counts\": " + counts_json(count(last.world));
    } else {
      s += ", \"step\": null, \"time\": null, \"state_hash\": null";
    }
    s += ", \"chunk_counts\": {\"checkpoint\": " + std::to_string(by_type[1]) + ", \"call\": " +
         std::to_string(by_type[2]) + ", \"hash\": " + std::to_string(by_type[3]) + ", \"end\": " +
         std::to_string(by_type[4]) + "}, \"checkpoints\": [";
    for (std::size_t k = 0; k < cks.size(); ++k) {
      const ChunkRef& c = chunks[cks[k]];
      const CheckpointInfo i = r.checkpoint_info(c);
      s += (k ? ", " : "") + std::string("{\"index\": ") + std::to_string(k) + ", \"step\": " + std::to_string(c.step) +
           ", \"time\": " + json_num(i.time) + ", \"state_hash\": \"" + hash_hex(i.state_hash) +
           "\", \"offset\": " + std::to_string(c.offset) + ", \"bytes\": " + std::to_string(c.length) + "}";
    }
    s += "], \"chunks\": [";
    for (std::size_t k = 0; k < chunks.size(); ++k) {
      const ChunkRef& c = chunks[k];
      s += (k ? ", " : "") + std::string("{\"type\": \"") + chunk_type_name(c.type) + "\", \"step\": " +
           std::to_string(c.step) + ", \"offset\": " + std::to_string(c.offset) + ", \"length\": " +
           std::to_string(c.length);
      if (c.type == ChunkType::call) s += ", \"name\": " + json_str(r.call(c).name);
      s += "}";
    }
    s += "]}\n";
    std::fputs(s.c_str(), stdout);
    return r.complete() ? 0 : 1;
  }
  std::printf("file:            %s (run record, %" PRIu64 " bytes)\n", path.c_str(), r.file_size());
  std::printf("format version:  %u (written by breccia %s)\n", r.header().format_version,
              r.header().library_version.c_str());
  std::printf("hash every:      %" PRId64 " steps, checkpoint every %" PRId64 " steps\n", r.header().hash_every,
              r.header().checkpoint_every);
  std::printf("chunks:          %zu (%zu checkpoint, %zu call, %zu hash, %zu end), steps %" PRId64 " to %" PRId64 "\n",
              chunks.size(), by_type[1], by_type[2], by_type[3], by_type[4], chunks.empty() ? 0 : chunks.front().step,
              last_step);
  if (r.complete())
    std::printf("status:          complete\n");
  else if (chunks.empty())
    std::printf("status:          header only: no chunk, not even the initial checkpoint\n");
  else if (r.tail_error().empty())
    std::printf("status:          not closed (no end chunk): the writer stopped between chunks\n");
  else
    std::printf("status:          damaged tail from byte %" PRIu64 ": %s\n", r.valid_end(), r.tail_error().c_str());
  std::printf("checkpoints:\n");
  for (std::size_t k = 0; k < cks.size(); ++k) {
    const ChunkRef& c = chunks[cks[k]];
    const CheckpointInfo i = r.checkpoint_info(c);
    std::printf("  [%zu] step %" PRId64 ", time %.9g s, state hash %s, %" PRIu64 " bytes at %" PRIu64 "\n", k, c.step,
                i.time, hash_hex(i.state_hash).c_str(), c.length, c.offset);
  }
  if (have_last) {
    std::printf("last checkpoint (step %" PRId64 "):\n", last.info.step);
    print_counts(count(last.world));
  }
  for (const auto& c : chunks) {
    if (c.type == ChunkType::call) {
      const CallChunk call = r.call(c);
      std::printf("call at step %" PRId64 ": %s (%zu bytes of arguments)\n", c.step, call.name.c_str(),
                  call.args.size());
    } else if (all_chunks) {
      std::printf("%-10s step %" PRId64 ", %" PRIu64 " bytes at %" PRIu64 "\n", chunk_type_name(c.type), c.step,
                  c.length, c.offset);
    }
  }
  return r.complete() ? 0 : 1;
}

}  // namespace

void add_inspect(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("inspect", "describe a checkpoint (.brc) or run record (.brr)");
  struct Opts {
    std::string file;
    bool json = false, chunks = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("file", o->file, "checkpoint or run record")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->json, "machine-readable output");
  cmd->add_flag("--chunks", o->chunks, "list every chunk of a record");
  cmd->callback([o, &exit_code] {
    auto bytes = read_file(o->file);  // the kind from the magic, not the extension
    switch (file_kind(bytes)) {
      case FileKind::checkpoint: exit_code = inspect_checkpoint(o->file, bytes, o->json); break;
      case FileKind::record: exit_code = inspect_record(o->file, std::move(bytes), o->json, o->chunks); break;
      case FileKind::unknown: throw FileError(o->file + ": not a breccia checkpoint or run record (bad magic)", 0);
    }
  });
}

}  // namespace breccia::cli
