// Contact geometry of one overlapping pair (docs/model.md section 2): normal
// from the chord, contact point at the overlap centroid, depth = area / L.
#pragma once
#include "geom/clip.hpp"

namespace breccia {

struct ContactGeom {
  double area = 0.0;   ///< overlap area, m^2
  Vec2 point;          ///< overlap centroid, m
  Vec2 normal;         ///< unit, from A to B
  /// Unit normal from the chord alone (no blending); the energy-conserving
  /// law uses it, since its force kn L vanishes with L and needs no fallback.
  Vec2 chord_normal;
  double depth = 0.0;  ///< area / max(L, l_min), m
  double chord = 0.0;  ///< chord length L, m
  /// Where the energy-conserving law's force L n acts: on the chord's line,
  /// placed so that its moment equals that of the normal pressure spread over
  /// A's boundary inside B; then W = kn * area is an exact potential for
  /// rotation as well as translation. m
  Vec2 mid;
};

/// Below this fraction of the smaller bounding radius the chord no longer
/// defines the normal alone (a polygon nearly inside another): the normal is
/// blended continuously toward the centroid-to-centroid direction and the depth
/// uses l_min = kChordMinFraction * r_min, so the force stays finite.
inline constexpr double kChordMinFraction = 0.01;

/// Turns an overlap into contact geometry. ca, cb: the centroids; lmin > 0.
inline ContactGeom contact_from_overlap(const Overlap& o, Vec2 ca, Vec2 cb, double lmin) {
  ContactGeom g;
  g.area = o.area;
  g.point = o.centroid;
  const double L = length(o.chord);
  Vec2 n{o.chord.y, -o.chord.x};  // perp-right of A's inner boundary: out of A
  const double L0 = length(n);
  g.chord_normal = L0 > 0.0 ? (1.0 / L0) * n : Vec2{1.0, 0.0};
  if (L < lmin) {
    Vec2 u = cb - ca;
    const double d = length(u);
    u = d > 0.0 ? (1.0 / d) * u : Vec2{1.0, 0.0};
    n = n + (lmin - L) * u;
  }
  const double nl = length(n);
  g.normal = nl > 0.0 ? (1.0 / nl) * n : Vec2{1.0, 0.0};
  g.chord = L;
  g.depth = o.area / (L > lmin ? L : lmin);
  g.mid = 0.5 * (o.p1 + o.p2);
  if (L > 0.0) {
    // Force F = (chord.y, -chord.x); p = mid + s t with cross(p, F) = moment.
    const Vec2 f{o.chord.y, -o.chord.x};
    const Vec2 t = (1.0 / L) * o.chord;
    const double txf = cross(t, f);
    if (txf != 0.0) g.mid = g.mid + ((o.moment - cross(g.mid, f)) / txf) * t;
  }
  return g;
}

}  // namespace breccia
