// The built-in journalled calls: the state-changing calls that the step driver
// itself records in a run record (arguments in format/call_args.hpp's codec).
//
//   name        args                                        effect
//   "step"      i64 n                                       the driver advanced n steps
//   "set_wall"  i32 wall, u8 mode (0 velocity, 1 stress),   wall.mode = mode; velocity (m/s) or
//               f64 value                                   target_stress (Pa, compression +) = value
//
// They are entries of the one registry (format/call_registry.hpp), beside the
// protocol's and the C API's.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "format/call_registry.hpp"
#include "format/record.hpp"
#include "step/world.hpp"

namespace breccia {

inline constexpr std::string_view kCallStep = "step";
inline constexpr std::string_view kCallSetWall = "set_wall";

std::string encode_step_args(std::int64_t n);
/// Throws FileError when the bytes are not one i64 >= 0.
std::int64_t decode_step_args(std::string_view args);

struct SetWallArgs {
  std::int32_t wall = 0;
  WallMode mode = WallMode::velocity;
  double value = 0.0;  ///< m/s (velocity mode) or Pa (stress mode)
};
std::string encode_set_wall_args(const SetWallArgs& a);
/// Throws FileError when the bytes are malformed.
SetWallArgs decode_set_wall_args(std::string_view args);

/// The state change of "set_wall"; throws std::invalid_argument (world
/// unchanged) for a wall index out of range or a non-finite value.
void set_wall(World& w, const SetWallArgs& a);

/// The registry entries of "step" and "set_wall".
std::vector<CallSpec> builtin_calls();

/// Applies any registered call (apply_call); kept for callers that name the built-ins.
void apply_builtin_call(World& w, const CallChunk& call);

}  // namespace breccia
