// The registry of journalled calls: every state-changing call a run record can
// hold, by name, with its typed arguments and the function that re-applies it.
// The core registers its own (format/calls.hpp: "step", "set_wall";
// format/protocol_calls.hpp: "protocol_state", "boundary"), the C API registers
// its brc_* calls; both replays (`breccia replay`, brc_replay) apply calls
// through apply_call, so a record written by either replays in either.
// Arguments are encoded with format/call_args.hpp (little-endian).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "format/call_args.hpp"
#include "format/record.hpp"
#include "step/world.hpp"

namespace breccia {

enum class ArgType : std::uint8_t { u8, i32, u32, i64, u64, f64, f64_array, i32_array, u8_array, blob, rest };
const char* arg_type_name(ArgType t);

struct ArgSpec {
  ArgType type;
  const char* name;
};

/// Re-applies a call: reads its arguments from `args` (in the order of the
/// spec) and changes the world, or throws (std::invalid_argument or
/// FileError, naming what is wrong) before changing it.
using ApplyCallFn = std::function<void(World&, CallArgsReader& args, const CallChunk& call)>;

struct CallSpec {
  std::string name;
  std::vector<ArgSpec> args;  ///< a trailing ArgType::rest takes every byte left
  ApplyCallFn apply;
};

/// Adds a call; throws std::invalid_argument for a name already registered.
void register_call(CallSpec spec);
/// nullptr for a name nobody registered.
const CallSpec* find_call(std::string_view name);
/// Every registered name, sorted.
std::vector<std::string> call_names();

/// Checks `args` against the spec's types: every argument complete and no byte
/// left over; FileError names the call and the argument otherwise.
void check_call_args(const CallSpec& spec, std::string_view args);

/// Applies any registered call (the apply callback of both replays). An
/// unknown name throws std::invalid_argument naming it and its step.
void apply_call(World& w, const CallChunk& call);

}  // namespace breccia
