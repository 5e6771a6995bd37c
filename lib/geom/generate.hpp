// Seeded generation of random angular convex polygons and of their sizes
// (docs/model.md section 5, stage 1). Uses only Rng and deterministic arithmetic
// (geom/trig.hpp), so an assembly is the same bits with any compiler or libm.
#pragma once
#include <vector>

#include "geom/rng.hpp"
#include "geom/vec2.hpp"

namespace breccia {

/// A random convex polygon: n vertices (n uniform in [min_vertices,
/// max_vertices], 3 <= min <= max <= 16) on a circle at angles 2 pi k/n + a
/// random phase + jitter up to +-0.35 of the angular step, counter-clockwise,
/// centroid at the origin, scaled so that its area is pi d^2/4 for d =
/// equivalent_diameter (m). Draws whose polygon fails validate_polygon or has
/// an edge shorter than min(0.15 d, half the regular n-gon's edge) are
/// rejected and redrawn with the same n (so n stays uniform).
std::vector<Vec2> random_angular_polygon(Rng& rng, int min_vertices, int max_vertices,
                                         double equivalent_diameter);

/// A size gradation: equivalent diameters in [d_min, d_max] (m), uniform in d
/// or, with log_uniform, uniform in log d.
struct Gradation {
  double d_min = 1.0;
  double d_max = 1.0;
  bool log_uniform = false;
};

/// One equivalent diameter (m) drawn from the gradation (one Rng draw).
double sample_diameter(Rng& rng, const Gradation& g);

}  // namespace breccia
