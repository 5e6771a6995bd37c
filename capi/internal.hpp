// What the C API's files share: the handle, the registry of live handles, the
// exception -> status guard, argument checks, and the journal hook. Not public:
// include/breccia/breccia.h is the only header users see.
#pragma once
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "breccia/breccia.h"
#include "journal.hpp"
#include "format/record.hpp"
#include "protocol/biaxial.hpp"
#include "protocol/crush.hpp"
#include "protocol/oedometer.hpp"
#include "step/world.hpp"

/// The world behind a handle. Callers never hold its address: they hold a
/// token of the registry (capi.cpp), looked up before anything is read, so a
/// stale or made-up handle is refused. `magic` is kLiveMagic while it lives.
struct brc_world {
  static constexpr std::uint64_t kLiveMagic = 0x6272635f776f726cull;  // "brc_worl"
  std::uint64_t magic = kLiveMagic;
  breccia::World w;  // the world of a low-level handle (see world())
  // A protocol world (brc_world_create_test, or a checkpoint with a protocol
  // blob): the test owns the world and drives its boundary every step.
  std::unique_ptr<breccia::BiaxialTest> test;
  // A crush world (brc_world_create_crush, or a checkpoint with a crush
  // blob), and the curve of the steps this handle ran (crush_api.cpp).
  std::unique_ptr<breccia::CrushTest> crush;
  struct CrushCurve {
    std::vector<double> displacement, force;
    std::int64_t every = 1;  // steps between points, as curve.csv's
  } curve;
  // An oedometer world (brc_world_create_oedometer, or a checkpoint with an
  // oedometer blob): its stages are in the test's state.
  std::unique_ptr<breccia::OedometerTest> oedo;
  bool shear = true;  // the test goes on past compaction
  bool refuse_unsafe_dt = true;
  bool dt_checked = false;  // reset by every change that can lower the critical step
  breccia::capi::RecorderPtr recorder;  // set while a run record is open
  std::int64_t record_hash_every = 0, record_checkpoint_every = 0;
  bool replaying = false;  // calls made by brc_replay are not journalled again
  // Why a step failed part-way (a diverged state), or empty. A failed world
  // can be read but not stepped or saved, until a checkpoint replaces it.
  std::string failed;

  bool is_protocol() const { return test != nullptr || crush != nullptr || oedo != nullptr; }
  std::string recorder_path() const;
  breccia::World& world() { return test ? test->world() : crush ? crush->world() : oedo ? oedo->world() : w; }
  const breccia::World& world() const {
    return test ? test->world() : crush ? crush->world() : oedo ? oedo->world() : w;
  }
};

namespace breccia {
struct Scenario;
}

namespace breccia::capi {

/// Thrown inside an entry point; the guard turns it into its status + message.
struct ApiError {
  brc_status status;
  std::string message;
};

[[noreturn]] inline void fail(brc_status s, std::string msg) { throw ApiError{s, std::move(msg)}; }

/// Clears the thread's message (done on entry of every status-returning call).
void clear_error();
/// Stores "fn: msg" as the thread's message and returns s.
brc_status set_error(brc_status s, const char* fn, const std::string& msg);

/// Maps any exception in flight to a status and message (call from catch (...)).
brc_status status_from_exception(const char* fn);

/// Runs body() (which returns void) and converts every exception. This is the
/// only way an entry point runs: no exception crosses the C boundary.
template <class F>
brc_status guarded(const char* fn, F&& body) noexcept {
  clear_error();
  try {
    body();
    return BRC_OK;
  } catch (...) {
    return status_from_exception(fn);
  }
}

/// The registry of live worlds (capi.cpp, handles.hpp): add returns the
/// token callers hold (index + generation, not the address); remove takes it.
brc_world* registry_add(brc_world* h);
void registry_remove(const brc_world* token);

/// The live world behind a caller's token, or ApiError(BRC_INVALID_HANDLE).
brc_world* live(const brc_world* token);

/// ApiError(BRC_INVALID_ARGUMENT) unless the caller's BRC_ABI_VERSION (passed
/// by the header's inline creators) is this library's.
void abi_ok(std::int32_t caller);

// ---- argument checks (each throws ApiError naming the argument) -------------
template <class T>
inline void need(const T* p, const char* name) {
  if (p == nullptr) fail(BRC_INVALID_ARGUMENT, std::string(name) + " is NULL");
}
std::string num(double v);
void finite(double v, const char* name);
void positive(double v, const char* name);     // finite and > 0
void nonnegative(double v, const char* name);  // finite and >= 0
void capacity_ok(std::int32_t capacity, const char* name = "capacity");
/// Sets *count = required; fails with BRC_BUFFER_TOO_SMALL when a buffer is
/// wanted (any_out) and capacity < required. Returns whether to fill.
bool sized(std::int64_t required, std::int32_t capacity, bool any_out, std::int32_t* count, const char* what);
void id_ok(std::int64_t id, std::int64_t n, const char* what);

/// Validates a brc_config and converts it.
breccia::StepConfig to_step_config(const brc_config& c);
void from_step_config(const breccia::StepConfig& s, brc_config& c);

inline constexpr std::int32_t kCookieWorldDef = 0x62726301;
inline constexpr std::int32_t kCookieConfig = 0x62726302;
inline constexpr std::int32_t kCookieMaterial = 0x62726303;
inline constexpr std::int32_t kCookieBondStrength = 0x62726304;
inline constexpr std::int32_t kCookieBaseParticle = 0x62726305;
inline constexpr std::int32_t kCookieRecord = 0x62726306;
inline constexpr std::int32_t kCookieCrush = 0x62726307;
inline constexpr std::int32_t kCookieOedometer = 0x62726308;

/// The scenario behind a caller's token (protocol_api.cpp), or
/// ApiError(BRC_INVALID_HANDLE).
const breccia::Scenario& scenario_of(const brc_scenario* token);

/// Called after every successful state-changing call: appends it to the open
/// run record, if any, and marks the time step for re-checking when asked.
void journal(brc_world* h, const Call& call, bool affects_dt);

/// Opens h's run record (journal.cpp); throws FileError.
void start_record(brc_world* h, const std::string& path, std::int64_t hash_every, std::int64_t checkpoint_every);

/// The protocol blob of a protocol world ("" for a low-level one).
std::string protocol_blob(const brc_world* h);
/// Makes h hold `w`, as a protocol world when `blob` is not empty.
void install_world(brc_world* h, breccia::World&& w, const std::string& blob);

/// Makes h a crush world running `t` (crush_api.cpp), with a new curve.
void install_crush(brc_world* h, std::unique_ptr<breccia::CrushTest> t);
/// One step of a crush world, with its curve points as curve.csv has them.
void crush_step(brc_world* h);
/// Makes h an oedometer world running `t` (oedometer_api.cpp).
void install_oedometer(brc_world* h, std::unique_ptr<breccia::OedometerTest> t);

/// Closes a record with the hash of `w`, its final state, reporting a write
/// error as FileError.
void close_record(Recorder& r, const breccia::World& w);

/// Re-executes a journalled call on `w` (brc_replay's apply callback).
void apply_journalled_call(breccia::World& w, const breccia::CallChunk& call);

/// ApiError(BRC_STATE_ERROR) when h is marked failed; `what` names the refused action.
void refuse_if_failed(const brc_world* h, const char* what);
/// Runs a stepping body; if it throws, marks h failed (the steps it made
/// cannot be undone) and reports BRC_STATE_ERROR naming the cause.
void step_or_mark_failed(brc_world* h, const std::function<void()>& body);

/// Steps the world (a protocol world: its test, at most to the end of the
/// current stage when `one_stage`); while a run record is open, in segments so
/// that the record gets its state hashes and checkpoints at their steps, and
/// with what the test changes outside the step (journal.cpp). Returns the
/// steps run.
std::int64_t step_recorded(brc_world* h, std::int64_t steps, bool one_stage = false);

}  // namespace breccia::capi
