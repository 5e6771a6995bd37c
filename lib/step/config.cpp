#include "step/config.hpp"

#include <cmath>
#include <cstdio>

namespace breccia {
namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

std::string dt_error(double dt) {
  if (std::isfinite(dt) && dt >= kDtMin && dt <= kDtMax) return {};
  return "dt = " + num(dt) + " s is outside the accepted range [1e-12, 1] s";
}

std::string physics_error(const PhysicsConfig& c) {
  if (std::string e = dt_error(c.dt); !e.empty()) return e;
  if (!std::isfinite(c.damp_t) || c.damp_t < 0.0) return "damp_t = " + num(c.damp_t) + " 1/s must be finite and >= 0";
  if (!std::isfinite(c.damp_r) || c.damp_r < 0.0) return "damp_r = " + num(c.damp_r) + " 1/s must be finite and >= 0";
  if (!std::isfinite(c.gravity.x) || !std::isfinite(c.gravity.y))
    return "gravity = (" + num(c.gravity.x) + ", " + num(c.gravity.y) + ") m/s^2 must be finite";
  if (!std::isfinite(c.skin) || c.skin < 0.0) return "skin = " + num(c.skin) + " m must be finite and >= 0";
  if (!std::isfinite(c.dt_safety) || c.dt_safety <= 0.0 || c.dt_safety > 1.0)
    return "dt_safety = " + num(c.dt_safety) + " must be in (0, 1]";
  if (static_cast<unsigned>(c.law) > 1) return "law = " + std::to_string(static_cast<unsigned>(c.law)) + " is not a contact law";
  return {};
}

std::string run_options_error(const RunOptions& r) {
  if (r.threads < 1 || r.threads > 1024) return "threads = " + std::to_string(r.threads) + " must be in 1..1024";
  if (static_cast<unsigned>(r.simd) > 3)
    return "simd = " + std::to_string(static_cast<unsigned>(r.simd)) + " is not a SIMD level (0..3)";
  return {};
}

}  // namespace breccia
