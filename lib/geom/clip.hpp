// Exact overlap of two convex polygons (Sutherland-Hodgman with edge labels) and
// of a convex polygon with a half-plane. The chord and crossing points come from
// the labels: an edge of the overlap lies on A's boundary or on B's, and a
// crossing point is where the label changes (docs/model.md section 2).
#pragma once
#include "geom/polygon.hpp"
#include "geom/vec2.hpp"

namespace breccia {

inline constexpr int kMaxOverlapVertices = 2 * kMaxVertices + 2;

struct Overlap {
  double area = 0.0;  ///< m^2 (per unit thickness)
  Vec2 centroid;      ///< centroid of A ∩ B, the contact point
  /// Sum of the edge vectors of A ∩ B that lie on A's boundary. With two
  /// crossings it is P2 - P1 (the chord, A's boundary walked counter-clockwise);
  /// with more it is the sum of the chords; it is zero when A lies inside B.
  Vec2 chord;
  /// Sum over those edges e of cross(midpoint_e, outward normal of e times its
  /// length), about the origin, N-free (m^2): the moment of the force
  /// distribution of the energy-conserving law (docs/model.md section 2).
  double moment = 0.0;
  Vec2 p1, p2;        ///< the crossing points when crossings == 2, else their mean twice
  int crossings = 0;  ///< boundary crossings (2 in the generic case)
};

/// Overlap of convex counter-clockwise polygons a[0..na) and b[0..nb) in one
/// frame. Returns false (out untouched) when the overlap has zero area.
bool overlap_convex(const Vec2* a, int na, const Vec2* b, int nb, Overlap& out);

/// Overlap of convex polygon b with the half-plane dot(p, n) <= offset (a wall's
/// solid side; n is the unit normal pointing out of the wall into the domain).
/// chord is the wall line's segment inside b, oriented so that perp-right of it
/// is n, as for overlap_convex with the wall as A.
bool overlap_halfplane(Vec2 n, double offset, const Vec2* b, int nb, Overlap& out);

/// Clip polygon v (convex, counter-clockwise) against the half-plane
/// dot(p, n) <= offset; returns the vertex count written to out.
int clip_halfplane(const Vec2* v, int nv, Vec2 n, double offset, Vec2* out);

}  // namespace breccia
