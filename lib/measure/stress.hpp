// Average stress of an assembly from its contact/bond forces or from its
// boundary forces, principal stresses and the mobilised friction (paper eq. 2;
// docs/model.md section 6). Pure functions over plain inputs: SI units, 2D, unit
// thickness (stress in N/m^2 = force per unit thickness / length).
#pragma once
#include <span>

#include "geom/vec2.hpp"

namespace breccia {

/// A 2x2 tensor, not assumed symmetric (the contact sum is symmetric only in
/// static equilibrium). First index = force component, second = branch/normal
/// component, as in sigma_ij = (1/A) sum f_i l_j (paper eq. 6).
struct Tensor2 {
  double xx = 0.0, xy = 0.0, yx = 0.0, yy = 0.0;
};

/// One contact or bond. force: the force acting on body B from body A;
/// branch: x_B - x_A (centroid to centroid). Swapping A and B negates both, so
/// the product is the same whichever body is called B.
/// Wall/boundary contact: the wall plays B and sits at the contact point, so
/// pass force = the force on the WALL from the body (minus the force on the
/// body) and branch = contact point - body centroid (equivalently: force on the
/// body and branch = body centroid - contact point).
/// Across a periodic boundary the branch is the minimum-image vector.
struct ForceBranch {
  Vec2 force;
  Vec2 branch;
};

/// Principal values of the symmetric part, s1 >= s3, and the direction of the
/// s1 axis measured from +x, in (-pi/2, pi/2].
struct Principal {
  double s1 = 0.0, s3 = 0.0;
  double angle_rad = 0.0;
};

/// sigma_ij = (1/A) sum_c f_i l_j (Love-Weber; Rothenburg & Bathurst 1989),
/// compression positive: a compressive contact pushes B away from A, so f is
/// along l and f.l > 0. area: the area of the region the contacts belong to
/// (m^2 per unit thickness), > 0. Throws std::invalid_argument otherwise.
Tensor2 average_stress(std::span<const ForceBranch> contacts, double area);

/// Stress from forces applied ON the assembly at boundary points (the wall
/// forces on the particles): sigma_ij = -(1/A) sum_k f_i (x_j - origin_j), from
/// the divergence theorem (integral of sigma over A = boundary integral of
/// t (x) x, tension positive), negated so that inward (compressive) forces give
/// positive stress. Independent of origin only when sum f = 0 (static
/// equilibrium); pass the assembly centre as origin to keep a small imbalance
/// from leaking in. points.size() must equal forces.size(); area > 0.
Tensor2 average_stress_boundary(std::span<const Vec2> points, std::span<const Vec2> forces,
                                double area, Vec2 origin = {});

inline Tensor2 symmetric_part(const Tensor2& t) {
  const double s = 0.5 * (t.xy + t.yx);
  return {t.xx, s, s, t.yy};
}
/// Mean in-plane stress (s1 + s3) / 2 = tr / 2.
inline double mean_stress(const Tensor2& t) { return 0.5 * (t.xx + t.yy); }

/// Principal values and major direction of the symmetric part of t. For an
/// isotropic tensor the direction is undefined and 0 is returned.
Principal principal(const Tensor2& t);

/// sin(phi_mob) = (s1 - s3) / (s1 + s3) (paper eq. 2). Defined as 0 when
/// s1 + s3 <= 0 (no confinement: no frictional strength to mobilise).
double sin_phi_mobilised(double s1, double s3);

}  // namespace breccia
