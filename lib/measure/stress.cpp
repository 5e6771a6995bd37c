#include "measure/stress.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace breccia {

namespace {
void check_area(double area) {
  if (!(area > 0.0) || !std::isfinite(area))
    throw std::invalid_argument("measure: area must be positive and finite");
}
}  // namespace

Tensor2 average_stress(std::span<const ForceBranch> contacts, double area) {
  check_area(area);
  Tensor2 s;
  for (const ForceBranch& c : contacts) {
    s.xx += c.force.x * c.branch.x;
    s.xy += c.force.x * c.branch.y;
    s.yx += c.force.y * c.branch.x;
    s.yy += c.force.y * c.branch.y;
  }
  const double inv = 1.0 / area;
  return {s.xx * inv, s.xy * inv, s.yx * inv, s.yy * inv};
}

Tensor2 average_stress_boundary(std::span<const Vec2> points, std::span<const Vec2> forces,
                                double area, Vec2 origin) {
  check_area(area);
  if (points.size() != forces.size())
    throw std::invalid_argument("average_stress_boundary: points and forces differ in length");
  Tensor2 s;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Vec2 x = points[k] - origin, f = forces[k];
    s.xx += f.x * x.x;
    s.xy += f.x * x.y;
    s.yx += f.y * x.x;
    s.yy += f.y * x.y;
  }
  const double inv = -1.0 / area;  // minus: compression positive
  return {s.xx * inv, s.xy * inv, s.yx * inv, s.yy * inv};
}

Principal principal(const Tensor2& t) {
  const double c = 0.5 * (t.xx + t.yy);
  const double d = 0.5 * (t.xx - t.yy);
  const double s = 0.5 * (t.xy + t.yx);
  const double r = std::hypot(d, s);
  // Major axis at half the angle of (d, s); atan2 gives (-pi, pi], but -pi
  // (from s = -0.0) would map to -pi/2, outside the half-open range.
  double ang = 0.5 * std::atan2(s, d);
  if (ang <= -0.5 * std::numbers::pi) ang += std::numbers::pi;
  return {c + r, c - r, ang};
}

double sin_phi_mobilised(double s1, double s3) {
  const double sum = s1 + s3;
  if (!(sum > 0.0)) return 0.0;
  return (s1 - s3) / sum;
}

}  // namespace breccia
