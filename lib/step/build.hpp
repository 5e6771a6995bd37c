// Building a world: materials, polygon bodies, bonded base particles, walls.
// Every function validates its input first and throws std::invalid_argument
// naming what was wrong, leaving the world unchanged.
#pragma once
#include <span>
#include <vector>

#include "step/world.hpp"

namespace breccia {

std::int32_t add_material(World& w, const Material& m);
std::int32_t add_bond_strength(World& w, const BondStrength& s);

/// Adds one rigid sub-particle from world-frame vertices (counter-clockwise,
/// convex); its centroid becomes the body position, angle 0. base < 0 means
/// "a base particle of its own" (base id = body id). Returns the body id.
std::int32_t add_polygon_body(World& w, std::span<const Vec2> vertices, std::int32_t material,
                              std::int32_t base = -1);

/// Bond stiffness choice (docs/model.md section 3): Kn Lb = Ks Lb = lambda kn.
struct BondSpec {
  std::int32_t strength = 0;  ///< index into World::bond_strengths
  double lambda = 2.0;        ///< bond-to-contact stiffness ratio
  /// Shared edges shorter than this x base size get no bond (above 10 parts,
  /// x sqrt(10 / parts): a fraction of the mean part's size, build.cpp).
  double min_edge_fraction = 0.05;
  /// Bond width as a fraction of the shared edge (PFC's parallel-bond radius
  /// multiplier): a bond of width w = width Lb at the edge's midpoint has
  /// normal and shear stiffness lambda kn width, Ktheta = (its kn) w^2 / 12,
  /// and its stresses are over w (docs/model.md section 3). 1: the whole edge.
  double width = 1.0;
};

/// Adds a base particle tiled by `parts` (world frame, each convex CCW, tiling
/// the base exactly) with one bond per shared edge. Returns the first body id.
std::int32_t add_base_particle(World& w, const std::vector<std::vector<Vec2>>& parts,
                               std::int32_t material, const BondSpec& spec);

/// Adds a bond between bodies i and j at the segment p0-p1 (world frame, the
/// edge they share); kn, ks in N/m, the rotational spring kn Lb^2 / 12.
std::int32_t add_bond(World& w, std::int32_t i, std::int32_t j, Vec2 p0, Vec2 p1, double kn, double ks,
                      std::int32_t strength);

/// Four walls bounding [x0, x1] x [y0, y1]: ids 0 bottom, 1 right, 2 top, 3 left.
void add_box_walls(World& w, double x0, double y0, double x1, double y1, std::int32_t material);

}  // namespace breccia
