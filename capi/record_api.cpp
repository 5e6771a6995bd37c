// C API: run records (start, stop) and their replay.
#include <cstdio>
#include <cstring>

#include "internal.hpp"
#include "format/replay.hpp"

using namespace breccia;
using namespace breccia::capi;

namespace {

template <std::size_t N>
void copy_text(char (&dst)[N], const std::string& s) {
  std::snprintf(dst, N, "%s", s.c_str());
}

}  // namespace

extern "C" {

brc_status brc_record_def_default(brc_record_def* def) {
  const char* const api = __func__;
  return guarded(api, [&] {
    need(def, "def");
    std::memset(def, 0, sizeof *def);
    def->hash_every = 100;
    def->checkpoint_every = 10000;
    def->cookie = kCookieRecord;
  });
}

brc_status brc_record_start(brc_world* world, const char* path, const brc_record_def* def) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    need(path, "path");
    if (path[0] == '\0') fail(BRC_INVALID_ARGUMENT, "path is empty");
    need(def, "def");
    if (def->cookie != kCookieRecord)
      fail(BRC_INVALID_ARGUMENT, "def not initialised (fill it with brc_record_def_default first)");
    if (def->hash_every < 0 || def->checkpoint_every < 0)
      fail(BRC_INVALID_ARGUMENT, "def.hash_every and def.checkpoint_every must be >= 0 (got " +
                                     std::to_string(def->hash_every) + ", " + std::to_string(def->checkpoint_every) +
                                     ")");
    if (h->recorder) fail(BRC_STATE_ERROR, "the world is already recording to " + h->recorder_path());
    refuse_if_failed(h, "start a record");
    start_record(h, path, def->hash_every, def->checkpoint_every);
  });
}

brc_status brc_record_stop(brc_world* world) {
  const char* const api = __func__;
  return guarded(api, [&] {
    brc_world* h = live(world);
    if (!h->recorder) fail(BRC_STATE_ERROR, "the world is not recording");
    RecorderPtr r = std::move(h->recorder);
    close_record(*r, h->world());
  });
}

brc_status brc_record_active(const brc_world* world, int32_t* out_active) {
  const char* const api = __func__;
  return guarded(api, [&] {
    const brc_world* h = live(world);
    need(out_active, "out_active");
    *out_active = h->recorder ? 1 : 0;
  });
}

brc_status brc_replay(const char* path, int32_t from_checkpoint, brc_replay_result* out) {
  brc_replay_result res;
  std::memset(&res, 0, sizeof res);
  res.divergent_step = -1;
  res.index = -1;
  res.index_step = -1;
  bool have = false;
  const brc_status s = guarded(__func__, [&] {
    need(path, "path");
    if (path[0] == '\0') fail(BRC_INVALID_ARGUMENT, "path is empty");
    if (from_checkpoint < 0)
      fail(BRC_INVALID_ARGUMENT, "from_checkpoint must be >= 0 (got " + std::to_string(from_checkpoint) + ")");
    const ReplayResult r = replay_record(std::string(path), from_checkpoint, apply_journalled_call);
    res.identical = r.identical ? 1 : 0;
    res.diverged = r.diverged ? 1 : 0;
    res.from_checkpoint = r.from_checkpoint;
    res.hashes_checked = r.hashes_checked;
    res.checkpoints_checked = r.checkpoints_checked;
    res.calls_applied = r.calls_applied;
    res.start_step = r.start_step;
    res.end_step = r.end_step;
    res.divergent_step = r.divergent_step;
    res.index = r.index;
    res.index_step = r.index_step;
    res.recorded_hash = r.recorded_hash;
    res.replayed_hash = r.replayed_hash;
    res.recorded_value = r.recorded_value;
    res.replayed_value = r.replayed_value;
    copy_text(res.array, r.array);
    std::string summary = r.summary();
    if (!r.record_warning.empty()) summary += " [" + r.record_warning + "]";
    copy_text(res.summary, summary);
    have = true;
    if (r.diverged) fail(BRC_REPLAY_MISMATCH, summary);
    if (!r.error.empty()) fail(BRC_FILE_ERROR, std::string(path) + ": " + summary);
  });
  if (out && have) *out = res;
  return s;
}

}  // extern "C"
