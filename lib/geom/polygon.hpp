// Convex polygons in a local or world frame: validation and mass properties
// (docs/model.md section 1).
#pragma once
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

/// Radius of the smallest circle about `centre` that holds every vertex.
double bounding_radius(std::span<const Vec2> v, Vec2 centre);

/// Diameter of the circle with the same area, m.
double equivalent_diameter(double area);

}  // namespace breccia
