// Structure-of-arrays storage of rigid sub-particles (docs/architecture.md).
// Every per-body quantity is its own array, indexed by body id 0..n-1.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "geom/vec2.hpp"

namespace breccia {

struct Bodies {
  // Kinematic state.
  std::vector<double> x, y;       ///< centroid, m
  std::vector<double> qc, qs;     ///< orientation as (cos, sin)
  std::vector<double> theta;      ///< accumulated angle (sum of w dt), rad
  std::vector<double> vx, vy;     ///< velocity at the last half step, m/s
  std::vector<double> w;          ///< angular velocity at the last half step, rad/s
  // Forces of the current step (gathered from contacts, bonds, boundary).
  std::vector<double> fx, fy;     ///< N
  std::vector<double> tq;         ///< N m
  // External loads set by a boundary controller before each step.
  std::vector<double> ex, ey, et; ///< N, N, N m
  // Constant properties.
  std::vector<double> mass, inv_mass;        ///< kg, 1/kg (0 for a fixed body)
  std::vector<double> inertia, inv_inertia;  ///< kg m^2, 1/(kg m^2)
  std::vector<double> area;                  ///< m^2
  std::vector<double> radius;                ///< bounding radius about the centroid, m
  std::vector<std::int32_t> material;        ///< index into World::materials
  std::vector<std::int32_t> base;            ///< base particle id
  std::vector<std::int32_t> vbegin, vcount;  ///< range in the flat vertex arrays
  // Vertices relative to the centroid in the body frame, one flat array.
  std::vector<Vec2> local;
  // Vertices in the world frame, refreshed by the transform stage each step.
  std::vector<Vec2> world;

  std::size_t size() const { return x.size(); }
  std::size_t vertex_count() const { return local.size(); }

  /// Adds a body whose local vertices (about the centroid, counter-clockwise)
  /// are given; returns its id. The caller has validated the polygon.
  std::int32_t add(std::span<const Vec2> local_vertices, double mass_kg, double inertia_kgm2,
                   double area_m2, std::int32_t material_id, std::int32_t base_id, Vec2 position,
                   double angle_rad);

  /// Refreshes world[] from local[] and the orientations.
  void transform_vertices(int threads);
};

}  // namespace breccia
