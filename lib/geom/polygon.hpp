// Convex polygons in a local or world frame: validation and mass properties
// (docs/model.md section 1).
#pragma once
#include <cmath>
#include <numbers>
#include <span>
#include <string>

#include "geom/vec2.hpp"

namespace breccia {

/// Largest accepted |vertex coordinate|, m.
inline constexpr double kMaxCoordinate = 1e15;

inline constexpr int kMinVertices = 3;
inline constexpr int kMaxVertices = 16;

/// Area, centroid and the polar second moment of area about the centroid
/// (J = integral of |r - c|^2 dA, m^4 per unit thickness). Mass m = rho A t,
/// inertia I = rho J t.
struct MassProps {
  double area = 0.0;
  Vec2 centroid;
  double polar_moment = 0.0;
};

/// Checks that the vertices form a valid sub-particle: 3..16 vertices, counter
/// clockwise, strictly convex, no repeated or collinear vertices, area > 0, all
/// finite. Returns an empty string when valid, else a message naming the failure.
std::string validate_polygon(std::span<const Vec2> v);

/// Signed area (positive for counter-clockwise), m^2.
double signed_area(std::span<const Vec2> v);

/// Mass properties of a simple polygon (shoelace formulas).
MassProps mass_properties(std::span<const Vec2> v);

/// The shoelace sums of a counter-clockwise polygon, taken about its first
/// vertex `origin` (for accuracy far from the origin): twice the area, the
/// centroid's first moments, and the second moments of x^2, y^2 and
/// x^2 + y^2, each times 12 (per unit thickness, m^2, m^3, m^4). One loop for
/// the mass properties of a body and the extent of the flexible boundary.
struct ShoelaceSums {
  Vec2 origin;
  double a2 = 0.0, cx = 0.0, cy = 0.0;
  double ixx = 0.0, iyy = 0.0, polar = 0.0;
  double area() const { return 0.5 * a2; }
  Vec2 centroid_from_origin() const { return {cx / (3.0 * a2), cy / (3.0 * a2)}; }
};
ShoelaceSums shoelace_sums(std::span<const Vec2> v);

/// Radius of the smallest circle about `centre` that holds every vertex.
double bounding_radius(std::span<const Vec2> v, Vec2 centre);

/// Diameter of the circle with the same area, m. (Inline: the contact loop
/// calls it once per contact.)
inline double equivalent_diameter(double area) { return 2.0 * std::sqrt(area / std::numbers::pi); }

}  // namespace breccia
