// The flexible stress-controlled boundary of DISC/POLY (docs/model.md section
// 5): the particles on the assembly's perimeter carry the forces of a target
// boundary stress, F_i = -sigma . n_i l_i, where n_i l_i is the outward
// normal-length of the boundary polygon that belongs to particle i, so the
// sample's outline is free to deform. The boundary polygon runs through the
// perimeter particles' centroids and the forces act there: then the applied
// stress (1/A) sum x_i F_i is exactly sigma, and it matches the internal
// stress from contacts with centroid-to-centroid branches, which a polygon
// through vertices would not. The perimeter is re-detected as the assembly
// deforms.
#pragma once
#include <cstdint>
#include <vector>

#include "state/boundary_loads.hpp"
#include "step/world.hpp"

namespace breccia {

/// The assembly's extent from the second moments of its solid area about the
/// area centroid (every body's own moment included): the axes of the ellipse
/// of the same moments, width = 4 sqrt(Ixx / As), height = 4 sqrt(Iyy / As),
/// area = pi width height / 4. Unlike the perimeter polygon it changes
/// continuously as grains move, so strains and the axial servo use it.
struct AssemblyExtent {
  double width = 0.0, height = 0.0, area = 0.0;  ///< m, m, m^2
  Vec2 centroid;
};
AssemblyExtent assembly_extent(const World& w);

/// Finds the perimeter of the assembly: for each of `sectors` equal angular
/// sectors about the area centroid of the bodies, the body owning the vertex
/// farthest from it; the polygon through those bodies' centroids, in angular
/// order, is the boundary. Deterministic.
void detect_perimeter(FlexibleBoundary& fb, const World& w);

/// Writes the boundary forces into bodies.ex/ey/et (zeroing every other body)
/// from the current positions, and updates the geometry fields. With a
/// prev_body perimeter the loads are blend x those of `body` plus (1 - blend)
/// x those of prev_body: each set alone applies exactly (sxx, syy), so the
/// blend does too, and the loads move continuously through a re-detection.
void apply_boundary_loads(FlexibleBoundary& fb, World& w, double blend = 1.0);

/// Geometry of the polygon through the perimeter centroids at the current
/// positions (blended with prev_body's as the loads are), without applying
/// anything.
void boundary_geometry(FlexibleBoundary& fb, const World& w, double blend = 1.0);

}  // namespace breccia
