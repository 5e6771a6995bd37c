// The protocol's journalled calls: what a biaxial test changes outside the
// time step (wall modes and speeds, friction at a stage change) is recorded as
// one "protocol_state" call, so a run record of a test replays with step_world
// alone (docs/file-formats.md).
#pragma once
#include <string>
#include <string_view>

#include "io/record.hpp"
#include "step/world.hpp"

namespace breccia {

inline constexpr std::string_view kCallProtocolState = "protocol_state";

/// Walls and materials of `w`, as the call's arguments.
std::string encode_protocol_state(const World& w);
/// Sets walls and materials from the arguments; throws FileError when they do
/// not fit the world (wall material out of range, wrong counts), leaving it unchanged.
void apply_protocol_state(World& w, std::string_view args);

/// Handles protocol_state and every built-in call (io/calls.hpp).
void apply_protocol_call(World& w, const CallChunk& call);

}  // namespace breccia
