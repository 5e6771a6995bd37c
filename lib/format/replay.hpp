// Replay of a run record: re-executes from the initial (or K-th embedded)
// checkpoint, applying the journalled calls at their steps and stepping with
// advance (the recorded step: boundary stage + step_world) between chunks, and verifies every recorded hash and checkpoint,
// the final state's hash of the end chunk among them (records of version 3 on).
// On a mismatch it reports the first divergent step, the first array whose
// hash differs and, from a recorded checkpoint, the first differing index.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "format/call_registry.hpp"
#include "format/record.hpp"
#include "step/world.hpp"

namespace breccia {

/// Applies one journalled call to the world. "step" calls never reach it:
/// replay steps the world itself (to each chunk's step and to the end).
using ApplyCall = std::function<void(World&, const CallChunk&)>;
/// Called once with the starting world and the protocol blob of the starting
/// checkpoint, before any chunk is replayed (the protocol layer restores its
/// own state here).
using ReplayStart = std::function<void(World&, std::string_view protocol_blob)>;

struct ReplayResult {
  /// Every hash and checkpoint of a complete (closed) record reproduced, at
  /// least one of them, the final state's hash among them, and no error.
  bool identical = false;
  /// Everything present reproduced, but the record was not closed (cut off,
  /// or its writer died): what came after its last chunk is unknown.
  bool incomplete = false;
  /// Everything present reproduced, but a record of a version before the
  /// final hash (1, 2) was closed after steps or calls that no hash covers:
  /// those are not vouched for (unverified_steps of them, from verified_step).
  bool unverified_end = false;
  std::int64_t unverified_steps = 0;
  std::uint32_t format_version = 0;  ///< of the record
  /// The step of the last hash or checkpoint that matched.
  std::int64_t verified_step = -1;
  std::int64_t hashes_checked = 0;   ///< hash chunks + checkpoint chunks compared
  std::int64_t checkpoints_checked = 0;
  std::int64_t calls_applied = 0;
  int from_checkpoint = 0;
  std::int64_t start_step = 0, end_step = 0;

  bool diverged = false;
  std::int64_t divergent_step = -1;  ///< first recorded step whose state differs
  std::string array;                 ///< first array (canonical order) whose hash differs there
  std::uint64_t recorded_hash = 0, replayed_hash = 0;  ///< state hashes at divergent_step
  /// First differing element of `array`, from a recorded checkpoint at
  /// divergent_step or, failing that, the next one (index_step tells which);
  /// -1 when the record holds no checkpoint at or after divergent_step.
  std::int64_t index = -1;
  std::int64_t index_step = -1;
  double recorded_value = 0.0, replayed_value = 0.0;

  std::string record_warning;  ///< e.g. a truncated tail (the complete chunks were still verified)
  std::string error;           ///< replay could not go on (a call failed, a bad chunk)

  /// One line: "replay: bit-identical (N hashes checked)", "replay: record not
  /// closed: ...", "replay: closed without a final hash ...", or the divergence.
  std::string summary() const;
};

ReplayResult replay_record(const RecordReader& record, int from_checkpoint = 0,
                           const ApplyCall& apply = apply_call, const ReplayStart& on_start = {});

/// Reads `path` (FileError if its header is unreadable) and replays it.
ReplayResult replay_record(const std::string& path, int from_checkpoint = 0,
                           const ApplyCall& apply = apply_call, const ReplayStart& on_start = {});

}  // namespace breccia
