// breccia inspect FILE [--json] [--chunks]: what a checkpoint or run record holds.
// A checkpoint is fully decoded (so inspect doubles as a validity check); a
// record is scanned chunk by chunk and reports where a damaged tail starts.
// Exit status 0 for a valid checkpoint or a complete record; 1 for a record
// that is not whole (not closed, a damaged tail, or no chunk at all).
#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "format/checkpoint.hpp"
#include "format/crush_blob.hpp"
#include "format/oedometer_blob.hpp"
#include "format/protocol_blob.hpp"
#include "format/record.hpp"
#include "format/state_hash.hpp"
#include "step/weibull_strength.hpp"

#include <nlohmann/json.hpp>

namespace breccia::cli {
namespace {

using Json = nlohmann::ordered_json;

// JSON numbers cannot be NaN or infinite: those are written as null.
Json num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// Paths and messages need not be UTF-8: invalid bytes become U+FFFD.
void print_json(const Json& j) {
  std::fputs(j.dump(-1, ' ', false, Json::error_handler_t::replace).c_str(), stdout);
  std::fputs("\n", stdout);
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

/// The bond strengths: shared entries, or one per bond (a strength law, whose
/// factors are each bond's sigma_t over entry 0's: step/weibull_strength.hpp).
struct Strengths {
  std::size_t entries = 0;
  bool per_bond = false;
  double min = 0.0, median = 0.0, max = 0.0;  ///< factors, when per bond
};
Strengths strengths(const World& w) {
  Strengths s;
  s.entries = w.bond_strengths.size();
  s.per_bond = per_bond_strengths(w);
  if (!s.per_bond) return s;
  std::vector<double> f = strength_factors(w);
  std::sort(f.begin(), f.end());
  s.min = f.front();
  s.max = f.back();
  const std::size_t n = f.size();
  s.median = n % 2 ? f[n / 2] : 0.5 * (f[n / 2 - 1] + f[n / 2]);
  return s;
}

Json strengths_json(const Strengths& s) {
  Json j = {{"entries", s.entries}, {"per_bond", s.per_bond}};
  j["factor"] = s.per_bond ? Json{{"min", num(s.min)}, {"median", num(s.median)}, {"max", num(s.max)}} : Json(nullptr);
  return j;
}

void print_strengths(const Strengths& s) {
  if (!s.per_bond) {
    std::printf("bond strengths:  %zu shared\n", s.entries);
    return;
  }
  std::printf("bond strengths:  one per bond (a strength law), factor min %.6g, median %.6g, max %.6g\n", s.min,
              s.median, s.max);
}

/// The protocol's view of its blob (empty when there is none or it is not the
/// biaxial test's).
std::string protocol_stage(const std::string& blob) {
  if (blob.empty()) return {};
  try {
    if (is_crush_blob(blob)) {
      const CrushImage c = decode_crush(blob);
      return c.state.stage == CrushStage::done ? std::string("crush done (") + crush_end_name(c.state.end) + ")"
                                               : std::string("crush loading");
    }
    if (is_oedometer_blob(blob)) {
      const OedometerImage c = decode_oedometer(blob);
      const std::size_t n = oedometer_targets(c.spec.settings).size();
      return c.state.stage >= static_cast<int>(n)
                 ? std::string("oedometer done (") + std::to_string(n) + " stages)"
                 : "oedometer stage " + std::to_string(c.state.stage) + " of " + std::to_string(n);
    }
    return stage_name(decode_protocol(blob).state.stage);
  } catch (const std::exception&) {
    return {};
  }
}

/// A crush's spec and state (format/crush_blob.hpp), in summary.json's
/// names; null when the blob is not a crush's.
Json crush_json(const std::string& blob) {
  if (!is_crush_blob(blob)) return nullptr;
  CrushImage c;
  try {
    c = decode_crush(blob);
  } catch (const FileError&) {
    return nullptr;
  }
  const CrushSpec& s = c.spec;
  const CrushState& st = c.state;
  Json j;
  j["diameter_m"] = num(s.diameter);
  j["size_index"] = s.size_index;
  j["grain_index"] = s.grain_index;
  j["done"] = st.stage == CrushStage::done;
  j["end"] = crush_end_name(st.end);
  j["steps"] = st.steps;
  j["peak_force_n_per_m"] = num(st.peak_force);
  j["sigma_pa"] = num(st.peak_force / s.diameter);
  j["displacement_at_peak_m"] = num(st.peak_displacement);
  j["peak_step"] = st.peak_step;
  const bool broke = st.first_break_step >= 0;
  j["first_break_step"] = broke ? Json(st.first_break_step) : Json(nullptr);
  j["first_break_force_n_per_m"] = broke ? num(st.first_break_force) : Json(nullptr);
  j["first_break_displacement_m"] = broke ? num(st.first_break_displacement) : Json(nullptr);
  j["largest_fragment_area_fraction"] = num(st.largest_fragment);
  j["platen_speed_m_s"] = num(st.speed);
  j["platen_friction"] = num(s.settings.platen_friction);
  j["force_drop"] = num(s.settings.force_drop);
  j["split_fraction"] = num(s.settings.split_fraction);
  const WeibullStrength& law = s.base.breakage.weibull;
  j["strength_law"] = law.on() ? Json{{"weibull_modulus", num(law.modulus)},
                                      {"weibull_reference_diameter_m", num(law.reference_diameter)},
                                      {"size_exponent", num(law.exponent())}}
                               : Json(nullptr);
  return j;
}

void print_crush(const Json& j) {
  std::printf("crush:           grain of d = %.6g m (size %d, grain %d), %s after %lld steps\n",
              j["diameter_m"].get<double>(), j["size_index"].get<int>(), j["grain_index"].get<int>(),
              j["done"].get<bool>() ? ("done, " + j["end"].get<std::string>()).c_str() : "loading",
              static_cast<long long>(j["steps"].get<std::int64_t>()));
  std::printf("                 peak force %.9g N/m at %.6g m (sigma = F / d = %.9g Pa), step %lld\n",
              j["peak_force_n_per_m"].get<double>(), j["displacement_at_peak_m"].get<double>(),
              j["sigma_pa"].get<double>(), static_cast<long long>(j["peak_step"].get<std::int64_t>()));
  if (!j["first_break_step"].is_null())
    std::printf("                 first break at step %lld, force %.9g N/m; largest fragment %.4g of the area\n",
                static_cast<long long>(j["first_break_step"].get<std::int64_t>()),
                j["first_break_force_n_per_m"].get<double>(), j["largest_fragment_area_fraction"].get<double>());
  std::printf("                 platens at %.6g m/s each, friction %.4g\n", j["platen_speed_m_s"].get<double>(),
              j["platen_friction"].get<double>());
  const Json& law = j["strength_law"];
  if (!law.is_null())
    std::printf("strength law:    Weibull m = %.6g, median 1 at d0 = %.6g m, scaling (d/d0)^-%.6g\n",
                law["weibull_modulus"].get<double>(), law["weibull_reference_diameter_m"].get<double>(),
                law["size_exponent"].get<double>());
}

Json counts_json(const Counts& c) {
  return {{"bodies", c.bodies},   {"bonds", c.bonds},
          {"bonds_intact", c.intact}, {"bonds_broken", c.bonds - c.intact},
          {"contacts", c.contacts}, {"wall_contacts", c.wall_contacts},
          {"walls", c.walls},     {"breaks", c.breaks}};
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
  const Json crush = crush_json(c.protocol_blob);
  if (json) {
    Json j;
    j["file"] = path;
    j["kind"] = "checkpoint";
    j["format_version"] = i.format_version;
    j["library_version"] = i.library_version;
    j["layout_hash"] = hex64(i.layout_hash);
    j["step"] = i.step;
    j["time"] = num(i.time);
    j["state_hash"] = hash_hex(i.state_hash);
    j["protocol_hash"] = c.protocol_blob.empty() ? Json(nullptr) : Json(hash_hex(protocol_hash(c.protocol_blob)));
    j["stage"] = stage.empty() ? Json(nullptr) : Json(stage);
    j["counts"] = counts_json(n);
    j["bond_strengths"] = strengths_json(strengths(c.world));
    j["crush"] = crush;
    // Physics (hashed) apart from the run options it was saved with (not hashed).
    j["physics"] = {{"dt_s", num(c.world.config.dt)}, {"damp_t_per_s", num(c.world.config.damp_t)},
                    {"damp_r_per_s", num(c.world.config.damp_r)}};
    j["run_options"] = {{"threads", c.world.config.threads}, {"simd", simd_name(c.world.config.simd)}};
    j["sizes"] = {{"file", file_size}, {"payload", i.payload_size}, {"compressed", i.compressed_size},
                  {"protocol_blob", c.protocol_blob.size()}};
    print_json(j);
    return 0;
  }
  std::printf("file:            %s (checkpoint, %" PRIu64 " bytes)\n", path.c_str(), file_size);
  std::printf("format version:  %u (written by breccia %s)\n", i.format_version, i.library_version.c_str());
  std::printf("layout hash:     %s\n", hex64(i.layout_hash).c_str());
  std::printf("step:            %" PRId64 "\n", i.step);
  std::printf("time:            %.17g s\n", i.time);
  if (!stage.empty()) std::printf("stage:           %s\n", stage.c_str());
  print_counts(n);
  print_strengths(strengths(c.world));
  if (!crush.is_null()) print_crush(crush);
  std::printf("dt:              %.17g s\n", c.world.config.dt);
  std::printf("run options:     %d threads, SIMD %s (not hashed)\n", c.world.config.threads,
              simd_name(c.world.config.simd));
  std::printf("state hash:      %s\n", hash_hex(i.state_hash).c_str());
  std::printf("payload:         %" PRIu64 " bytes, %" PRIu64 " compressed (%.1fx)\n", i.payload_size,
              i.compressed_size, static_cast<double>(i.payload_size) / static_cast<double>(i.compressed_size));
  std::printf("protocol blob:   %zu bytes\n", c.protocol_blob.size());
  // The state hash covers the World; the protocol hash the test driving it.
  if (!c.protocol_blob.empty())
    std::printf("protocol hash:   %s\n", hash_hex(protocol_hash(c.protocol_blob)).c_str());
  return 0;
}

int inspect_record(const std::string& path, const InputFile& f, bool json, bool all_chunks) {
  const RecordReader r(f);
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
    Json j;
    j["file"] = path;
    j["kind"] = "record";
    j["format_version"] = r.header().format_version;
    j["library_version"] = r.header().library_version;
    j["hash_every"] = r.header().hash_every;
    j["checkpoint_every"] = r.header().checkpoint_every;
    j["complete"] = r.complete();
    j["final_hash"] = r.has_final_hash();
    j["tail_error"] = r.tail_error().empty() ? Json(nullptr) : Json(r.tail_error());
    j["valid_end"] = r.valid_end();
    j["file_size"] = r.file_size();
    j["last_step"] = last_step;
    j["step"] = have_last ? Json(last.info.step) : Json(nullptr);
    j["time"] = have_last ? num(last.info.time) : Json(nullptr);
    j["state_hash"] = have_last ? Json(hash_hex(last.info.state_hash)) : Json(nullptr);
    if (have_last) j["counts"] = counts_json(count(last.world));
    j["chunk_counts"] = {{"checkpoint", by_type[1]}, {"call", by_type[2]}, {"hash", by_type[3]}, {"end", by_type[4]}};
    Json ck = Json::array();
    for (std::size_t k = 0; k < cks.size(); ++k) {
      const ChunkRef& c = chunks[cks[k]];
      const CheckpointInfo i = r.checkpoint_info(c);
      ck.push_back({{"index", k}, {"step", c.step}, {"time", num(i.time)}, {"state_hash", hash_hex(i.state_hash)},
                    {"offset", c.offset}, {"bytes", c.length}});
    }
    j["checkpoints"] = std::move(ck);
    Json ch = Json::array();
    for (const ChunkRef& c : chunks) {
      Json e = {{"type", chunk_type_name(c.type)}, {"step", c.step}, {"offset", c.offset}, {"length", c.length}};
      if (c.type == ChunkType::call) e["name"] = r.call(c).name;
      ch.push_back(std::move(e));
    }
    j["chunks"] = std::move(ch);
    print_json(j);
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
  if (r.has_final_hash())
    std::printf("status:          complete, closed with the final state's hash\n");
  else if (r.complete())
    std::printf("status:          complete, closed without a final state hash (a version %u record: the steps after "
                "its last hash are vouched for by none)\n",
                r.header().format_version);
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
    // The kind from the magic, not the extension; then each reader checks
    // its header before it reads the rest.
    const InputFile f(o->file);
    switch (file_kind(f.head(12))) {
      case FileKind::checkpoint: exit_code = inspect_checkpoint(o->file, read_checkpoint_file(f), o->json); break;
      case FileKind::record: exit_code = inspect_record(o->file, f, o->json, o->chunks); break;
      case FileKind::unknown: throw FileError(o->file + ": not a breccia checkpoint or run record (bad magic)", 0);
    }
  });
}

}  // namespace breccia::cli
