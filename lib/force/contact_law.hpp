// The contact law (docs/model.md section 2): linear normal spring on the
// equivalent depth, incremental shear spring with Coulomb slip.
#pragma once
#include "geom/vec2.hpp"

namespace breccia {

struct ContactForce {
  double fn;  ///< normal force on B along n, >= 0, N
  double ft;  ///< tangential force on B along t = perp(n), N (new history)
};

/// vrel_t: tangential relative velocity of B's material point over A's at the
/// contact, m/s. ft_old: the stored spring, N. The spring is a scalar along the
/// current tangent, which is the old vector rotated with the normal.
inline ContactForce contact_force(double kn, double ks, double mu, double depth, double vrel_t,
                                  double ft_old, double dt) {
  ContactForce f;
  f.fn = kn * depth;  // depth >= 0: never tensile
  double ft = ft_old - ks * (vrel_t * dt);
  const double lim = mu * f.fn;
  if (ft > lim) ft = lim;
  if (ft < -lim) ft = -lim;
  f.ft = ft;
  return f;
}

/// Velocity of the material point p of a body at x moving with (v, w).
inline Vec2 point_velocity(Vec2 v, double w, Vec2 x, Vec2 p) { return v + w * perp(p - x); }

}  // namespace breccia
