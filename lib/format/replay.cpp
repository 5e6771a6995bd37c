#include "format/replay.hpp"

#include <cinttypes>
#include <cstdio>
#include <exception>
#include <limits>

#include "boundary/advance.hpp"
#include "format/calls.hpp"
#include "format/checkpoint.hpp"
#include "format/diff.hpp"
#include "format/state_hash.hpp"

namespace breccia {

namespace {

/// First array (in the recorded order) whose hash differs from the replayed one.
std::string first_differing_array(const std::vector<NamedHash>& recorded, const std::vector<NamedHash>& replayed) {
  for (std::size_t k = 0; k < recorded.size(); ++k) {
    const NamedHash* mine = nullptr;
    if (k < replayed.size() && replayed[k].name == recorded[k].name) {
      mine = &replayed[k];
    } else {
      for (const auto& r : replayed)
        if (r.name == recorded[k].name) mine = &r;
    }
    if (!mine || mine->hash != recorded[k].hash) return recorded[k].name;
  }
  return "(state hash only: the array lists differ)";
}

std::uint64_t combine(const std::vector<NamedHash>& hs) {
  std::vector<std::uint64_t> v;
  v.reserve(hs.size());
  for (const auto& h : hs) v.push_back(h.hash);
  return xxh3({reinterpret_cast<const std::uint8_t*>(v.data()), v.size() * sizeof(std::uint64_t)});
}

/// Fills index/values from a recorded state compared with the replayed one.
void locate(ReplayResult& r, const World& recorded, const World& replayed, std::int64_t step) {
  const WorldDiff d = diff_worlds(recorded, replayed);
  const ArrayDiff* a = d.find(r.array);
  if (!a || a->identical()) a = d.first_difference();
  if (!a) return;
  if (r.array.empty() || r.array[0] == '(') r.array = a->name;
  if (a->name != r.array) r.array += " (at step " + std::to_string(step) + ": " + a->name + ")";
  r.index = a->first_index;
  r.index_step = step;
  r.recorded_value = a->first_a;
  r.replayed_value = a->first_b;
}

/// Compares a hash chunk (or a final hash) with the replayed world: true if it
/// matches, false with the divergence filled in; throws if the chunk is corrupt.
bool matches_hash(const RecordReader& rec, const ChunkRef& c, const World& w, ReplayResult& r) {
  const HashChunk h = rec.hash(c);
  const auto mine = array_hashes(w);
  const std::uint64_t mh = combine(mine);
  const std::string what = c.type == ChunkType::end ? "final hash" : "hash chunk";
  // Every hash the chunk carries is checked: its layout (the list of
  // arrays), and its array hashes against its own state hash.
  if (h.layout != layout_hash() || h.arrays.size() != mine.size())
    throw FileError(what + " at step " + std::to_string(c.step) + ": layout hash " + hex64(h.layout) + " with " +
                    std::to_string(h.arrays.size()) + " arrays, this library's is " + hex64(layout_hash()) + " with " +
                    std::to_string(mine.size()));
  if (combine(h.arrays) != h.state_hash)
    throw FileError(what + " at step " + std::to_string(c.step) +
                    ": its array hashes do not combine to its state hash (the chunk is corrupt)");
  ++r.hashes_checked;
  if (mh == h.state_hash) return true;
  r.diverged = true;
  r.divergent_step = c.step;
  r.recorded_hash = h.state_hash;
  r.replayed_hash = mh;
  r.array = first_differing_array(h.arrays, mine);
  return false;
}

}  // namespace

std::string ReplayResult::summary() const {
  char buf[768];
  if (identical) {
    std::snprintf(buf, sizeof buf, "replay: bit-identical (%" PRId64 " hashes checked)", hashes_checked);
    return buf;
  }
  if (unverified_end) {
    const std::string what =
        unverified_steps > 0
            ? "its last " + std::to_string(unverified_steps) + " steps (" + std::to_string(verified_step) + " to " +
                  std::to_string(end_step) + ") are"
            : "the calls journalled after its last hash (step " + std::to_string(verified_step) + ") are";
    return "replay: closed without a final hash (a version " + std::to_string(format_version) + " record): " +
           what + " not vouched for by any hash; the " + std::to_string(hashes_checked) +
           " hashes before them all matched";
  }
  if (incomplete) {
    std::snprintf(buf, sizeof buf,
                  "replay: record not closed: replayed steps %" PRId64 " to %" PRId64 ", %" PRId64
                  " hashes checked, all identical (last at step %" PRId64 "); what followed is not in the record",
                  start_step, end_step, hashes_checked, verified_step);
    return buf;
  }
  if (diverged) {
    std::string s = "replay: diverged at step " + std::to_string(divergent_step) + ": array " + array;
    if (index >= 0) {
      std::snprintf(buf, sizeof buf, ", index %" PRId64 "%s (recorded %.17g, replayed %.17g)", index,
                    index_step != divergent_step ? (" at step " + std::to_string(index_step)).c_str() : "",
                    recorded_value, replayed_value);
      s += buf;
    } else {
      s += ", index unknown (no recorded checkpoint at or after that step)";
    }
    s += "; state hash recorded " + hash_hex(recorded_hash) + ", replayed " + hash_hex(replayed_hash);
    return s;
  }
  return "replay: failed: " + error;
}

ReplayResult replay_record(const std::string& path, int from_checkpoint, const ApplyCall& apply_call,
                           const ReplayStart& on_start) {
  const RecordReader rec(path);
  return replay_record(rec, from_checkpoint, apply_call, on_start);
}

ReplayResult replay_record(const RecordReader& rec, int from_checkpoint, const ApplyCall& apply_call,
                           const ReplayStart& on_start) {
  ReplayResult r;
  r.from_checkpoint = from_checkpoint;
  r.format_version = rec.header().format_version;
  if (rec.tail_corrupt()) {
    r.error = "the record is corrupt: " + rec.tail_error();
    return r;
  }
  if (!rec.tail_error().empty())
    r.record_warning = rec.name() + ": record has a bad tail: " + rec.tail_error() + "; verified the " +
                       std::to_string(rec.chunks().size()) + " complete chunks before it";
  const auto cks = rec.checkpoint_chunks();
  if (cks.empty()) {
    r.error = rec.name() + ": record holds no complete initial checkpoint";
    return r;
  }
  if (from_checkpoint < 0 || static_cast<std::size_t>(from_checkpoint) >= cks.size()) {
    r.error = "no embedded checkpoint " + std::to_string(from_checkpoint) + " (the record has " +
              std::to_string(cks.size()) + ", numbered from 0 = initial)";
    return r;
  }
  const auto& chunks = rec.chunks();
  World w;
  try {
    LoadedCheckpoint start = rec.checkpoint(chunks[cks[from_checkpoint]]);
    w = std::move(start.world);
    if (on_start) on_start(w, start.protocol_blob);
  } catch (const std::exception& e) {
    r.error = e.what();
    return r;
  }
  r.start_step = w.step;
  // How far the record lets the replay step: the writer puts a hash chunk at
  // every multiple of H it reaches and a checkpoint at every multiple of C,
  // and journals each "step n" before taking it. So the world never goes
  // past the next multiple after the last hash (or checkpoint), nor past the
  // end of the last step call: a corrupt step (INT64_MAX) is refused instead
  // of being stepped to. A call beyond that (a checkpoint loaded at a later
  // step) must bring the world to its step itself.
  const std::int64_t H = rec.header().hash_every, C = rec.header().checkpoint_every;
  std::int64_t last_hash = w.step, last_ckpt = w.step, calls_end = w.step;
  auto horizon = [&] {
    auto next = [](std::int64_t last, std::int64_t every) { return (last / every + 1) * every; };
    std::int64_t h = calls_end;
    if (H > 0) h = std::max(h, next(last_hash, H));
    if (C > 0) h = std::max(h, next(last_ckpt, C));
    return h;
  };
  auto past_horizon = [&](std::int64_t step, const char* what) {
    return FileError(std::string(what) + " at step " + std::to_string(step) + " lies past step " +
                     std::to_string(horizon()) + ", the furthest its hash and step chunks allow (hash_every " +
                     std::to_string(H) + ", checkpoint_every " + std::to_string(C) + "): the record is corrupt");
  };
  // Whether the world changed (a step or a call) since the start or the last
  // hash that matched.
  bool unverified = false;
  auto verified = [&](std::int64_t step) {
    r.verified_step = std::max(r.verified_step, step);
    unverified = false;
  };

  auto checkpoint_at = [&](std::int64_t step) -> const ChunkRef* {
    for (const auto& c : chunks)
      if (c.type == ChunkType::checkpoint && c.step == step) return &c;
    return nullptr;
  };

  bool locating = false;  // diverged, looking for a later checkpoint to name the index
  try {
    for (std::size_t k = cks[from_checkpoint] + 1; k < chunks.size(); ++k) {
      const ChunkRef& c = chunks[k];
      if (c.step < w.step) {
        r.error = "chunk " + std::to_string(k) + " at step " + std::to_string(c.step) + " is behind the world (step " +
                  std::to_string(w.step) + ")";
        break;
      }
      const bool beyond = c.step > horizon();
      if (beyond && c.type != ChunkType::call) throw past_horizon(c.step, chunk_type_name(c.type));
      if (c.type == ChunkType::hash) last_hash = c.step;
      if (c.type == ChunkType::checkpoint) last_ckpt = c.step;
      if (!beyond && c.step > w.step) {
        advance(w, c.step - w.step);
        unverified = true;
      }
      if (c.type == ChunkType::call) {
        const CallChunk call = rec.call(c);
        if (call.name == kCallStep) {
          if (beyond) throw past_horizon(c.step, "step call");
          const std::int64_t n = decode_step_args(call.args);
          if (n > std::numeric_limits<std::int64_t>::max() - call.step)
            throw FileError("step call at step " + std::to_string(call.step) + " with a bad count " +
                            std::to_string(n));
          calls_end = std::max(calls_end, call.step + n);
        } else {
          apply_call(w, call);
          ++r.calls_applied;
          unverified = true;
          if (beyond && w.step != c.step) throw past_horizon(c.step, "call");
          // A call that moved the world (a loaded checkpoint) restarts the cadence.
          if (beyond) last_hash = last_ckpt = calls_end = w.step;
        }
      } else if (c.type == ChunkType::end && !locating) {
        // Version 3 on: the final state's hash. Before: nothing vouches for
        // what changed since the last hash, which is said, not passed.
        if (c.length > 0 && !matches_hash(rec, c, w, r)) {
          if (const ChunkRef* ck = checkpoint_at(c.step)) locate(r, rec.checkpoint(*ck).world, w, c.step);
        } else if (c.length > 0) {
          verified(c.step);
        } else if (unverified) {
          r.unverified_end = true;
          r.unverified_steps = c.step - std::max<std::int64_t>(r.verified_step, r.start_step);
        }
      } else if (c.type == ChunkType::hash && !locating) {
        if (!matches_hash(rec, c, w, r)) {
          if (const ChunkRef* ck = checkpoint_at(c.step)) {
            locate(r, rec.checkpoint(*ck).world, w, c.step);
            break;
          }
          locating = true;
        } else {
          verified(c.step);
        }
      } else if (c.type == ChunkType::checkpoint) {
        if (locating) {
          locate(r, rec.checkpoint(c).world, w, c.step);
          break;
        }
        // Decoded whole: its state must match its own recorded hash too.
        const LoadedCheckpoint ck = rec.checkpoint(c);
        const std::uint64_t mh = state_hash(w);
        ++r.hashes_checked;
        ++r.checkpoints_checked;
        if (mh != ck.info.state_hash) {
          r.diverged = true;
          r.divergent_step = c.step;
          r.recorded_hash = ck.info.state_hash;
          r.replayed_hash = mh;
          locate(r, ck.world, w, c.step);
          break;
        }
        verified(c.step);
      }
    }
    // A closed record ends at its end chunk's step (reached above). One that
    // was cut off stops at its last chunk: what came after is not known.
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  r.end_step = w.step;
  const bool ok = !r.diverged && r.error.empty();
  if (ok && r.hashes_checked == 0)
    r.error = "nothing to verify: the record holds no hash or checkpoint after its starting state";
  r.incomplete = ok && r.hashes_checked > 0 && !rec.complete();
  r.identical = ok && r.hashes_checked > 0 && rec.complete() && !r.unverified_end;
  if (!ok || r.hashes_checked == 0) r.unverified_end = false;
  return r;
}

}  // namespace breccia
