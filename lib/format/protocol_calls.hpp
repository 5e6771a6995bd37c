// The protocol's journalled calls (entries of format/call_registry.hpp): what a
// biaxial test changes outside the recorded step, so that a run record of a
// test replays with advance() alone (docs/file-formats.md).
//   "protocol_state"  walls and materials after a stage change (wall modes
//                     and speeds, the platens of a flexible test, friction)
//   "boundary"        World::boundary: the flexible boundary's perimeter,
//                     stresses and schedule, at the start of a record, at a
//                     stage change and after every embedded checkpoint (so a
//                     replay from any checkpoint has it)
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "format/call_registry.hpp"
#include "format/record.hpp"
#include "step/world.hpp"

namespace breccia {

inline constexpr std::string_view kCallProtocolState = "protocol_state";
inline constexpr std::string_view kCallBoundary = "boundary";

/// Walls and materials of `w`, as the call's arguments.
std::string encode_protocol_state(const World& w);
/// Sets walls and materials from the arguments (`format_version`: of the
/// record; version 1 wrote them as a cereal portable-binary image); throws
/// FileError when they do not fit the world (wall material out of range,
/// wrong counts), leaving it unchanged.
void apply_protocol_state(World& w, std::string_view args, std::uint32_t format_version = kRecordFormatVersion);

std::string encode_boundary(const BoundaryLoads& b);
/// Sets w.boundary; throws FileError (world unchanged) for a perimeter entry
/// out of range or a bad schedule. Records before format 4 carry no fading
/// perimeter.
void apply_boundary(World& w, std::string_view args, std::uint32_t format_version = kRecordFormatVersion);

/// The registry entries of "protocol_state" and "boundary".
std::vector<CallSpec> protocol_calls();

/// Handles every registered call (apply_call).
void apply_protocol_call(World& w, const CallChunk& call);

/// A protocol world's record: at its start, the boundary; after each step,
/// the walls and materials when the stage changed, then the writer's hash and
/// checkpoint chunks (after_step), then the boundary when the stage changed or
/// a checkpoint was written. The CLI's --record and the C API both call these.
void journal_protocol_start(RecordWriter& rec, const World& w);
void journal_protocol_step(RecordWriter& rec, const World& w, bool stage_changed, std::string_view protocol_blob = {});

}  // namespace breccia
