// Rigid walls: lines that bodies touch through the contact law. A wall is the
// half-plane dot(p, n) <= offset, n pointing into the domain. Its offset moves
// at `velocity` (m/s along n), set by a controller (step/walls.hpp: the stress servo).
#pragma once
#include <cstdint>
#include <vector>

#include "geom/vec2.hpp"

namespace breccia {

enum class WallMode : std::uint8_t { velocity = 0, stress = 1 };

struct Wall {
  Vec2 normal{0.0, 1.0};  ///< unit, into the domain
  double offset = 0.0;    ///< m
  double velocity = 0.0;  ///< m/s along normal (positive moves into the domain)
  WallMode mode = WallMode::velocity;
  double target_stress = 0.0;  ///< Pa (compression +), for WallMode::stress
  /// Servo: each step the wall aims to close this fraction of the stress
  /// error, from the stiffness of the contacts it touches (step/walls.cpp).
  double servo_alpha = 0.1;
  /// Integral action, 1/s (0: proportional only). With it the servo runs in
  /// incremental form, v += g (e - e_prev) + g servo_integral dt e, so a wall
  /// that must keep moving holds its stress with no steady error.
  double servo_integral = 0.0;
  double max_speed = 1.0;      ///< servo speed limit, m/s
  /// The wall's length for its stress: the gap between walls span_a and span_b
  /// (parallel, facing each other), or `length` when span_a < 0.
  std::int32_t span_a = -1, span_b = -1;
  double length = 1.0;         ///< m
  std::int32_t material = 0;
  double mu = 0.0;             ///< wall friction (0: frictionless platens)
  // Results of the last step.
  double force_n = 0.0;        ///< total normal force on the wall's bodies, N
  double force_t = 0.0;        ///< total tangential force, N
  std::int32_t contacts = 0;   ///< bodies touching it
  double stress = 0.0;         ///< force_n / length, Pa (compression +)
};

/// Distance (m) of the point (x, y) from wall wl's face, positive into the
/// domain: a bounding circle of radius r there touches the wall when
/// !(wall_gap >= r).
inline double wall_gap(const Wall& wl, double x, double y) { return dot(wl.normal, Vec2{x, y}) - wl.offset; }

}  // namespace breccia
