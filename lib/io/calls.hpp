// The built-in journalled calls: the state-changing calls that the step driver
// itself records in a run record, and that the default replay understands.
//
//   name        args (little-endian)                         effect
//   "step"      i64 n                                       the driver advanced n steps
//   "set_wall"  i32 wall, u8 mode (0 velocity, 1 stress),   wall.mode = mode; velocity (m/s) or
//               f64 value                                   target_stress (Pa, compression +) = value
//
// Other layers journal their own calls with their own names (e.g. the
// protocol's) and pass an apply callback to replay_record that handles them,
// delegating the built-ins to apply_builtin_call.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

#include "io/record.hpp"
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

/// Applies a built-in call: "set_wall" as above, "step" as step_world(w, n).
/// Throws std::invalid_argument naming the call for any other name.
void apply_builtin_call(World& w, const CallChunk& call);

}  // namespace breccia
