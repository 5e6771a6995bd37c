// Contact-normal fabric and force anisotropies (paper eqs. 3-5, 7; Rothenburg &
// Bathurst 1989, Geotechnique 39(4)): E(theta) = [1 + a cos 2(theta - theta_a)] / 2pi,
// fn(theta) = f0 [1 + a_n cos 2(theta - theta_n)],
// ft(theta) = -f0 a_t sin 2(theta - theta_t).
// Amplitudes are returned >= 0 with their own direction in (-pi/2, pi/2]; a
// force anisotropy whose direction is 90 degrees from the fabric's is the
// "negative" coefficient of the coaxial form (see coaxial()).
#pragma once
#include <span>
#include <vector>

#include "geom/vec2.hpp"

namespace breccia {

/// One force-carrying contact. normal: unit normal n pointing from body A to
/// body B; fn = f.n >= 0 and ft = f.t with t = perp(n), where f is the force on
/// B. Swapping A and B flips n, t and f together, so fn, ft and t (x) n are
/// unchanged: the sample does not depend on which body is called B.
struct ContactSample {
  Vec2 normal;
  double fn = 0.0;
  double ft = 0.0;
};

/// The sample of force f (on B) at a contact with unit normal n (A to B).
inline ContactSample contact_sample(Vec2 n, Vec2 f) { return {n, dot(f, n), dot(f, perp(n))}; }

struct Anisotropy {
  double a = 0.0, theta_a = 0.0;      ///< fabric (eq. 3)
  double a_n = 0.0, theta_n = 0.0;    ///< normal force (eq. 4)
  double a_t = 0.0, theta_t = 0.0;    ///< tangential force (eq. 5)
  /// The constant term f0 of eq. 4: the orientation average of fn(theta), NOT
  /// the contact average, which is f0 (1 + a a_n cos 2(theta_a - theta_n) / 2).
  double f0 = 0.0;
  int n = 0;  ///< contacts used
};

/// Default measure (docs/model.md section 6). Contacts are binned by orientation
/// into `bins` equal bins over [0, pi) (n and -n are one orientation); the bin
/// fractions and the bin means of fn and ft are least-squares fitted (empty
/// bins skipped) with c0 + c1 cos 2theta + c2 sin 2theta at the bin centres.
/// The second-harmonic coefficients are divided by sinc(pi/bins), the factor by
/// which averaging over a bin of width pi/bins attenuates cos 2theta: this
/// makes a exact for counts drawn from E(theta), and a_n, a_t exact when the
/// fabric is isotropic (otherwise a bias O((pi/bins)^2 a a_n) remains).
/// a and theta_a come from the binned fractions (not the tensor), so the three
/// coefficients are measured alike. bins >= 3 (fewer cannot resolve cos 2theta);
/// throws std::invalid_argument otherwise. No contacts: all zero.
/// Force amplitudes are 0 when fewer than 3 bins are occupied (f0 is then the
/// mean of the bin means) or f0 <= 0. With the correction a may exceed 2 for a
/// degenerate set (all contacts in one bin reads 2 / sinc).
Anisotropy anisotropy_binned(std::span<const ContactSample> contacts, int bins = 18);

/// Tensor variant (Rothenburg & Bathurst 1989; Ouadfel & Rothenburg 2001,
/// Mech. Mater. 33): F = (1/N) sum n (x) n, a = 2 (F1 - F2), theta_a = major
/// direction of F. Each contact is then weighted by w = 1 / (1 + a cos
/// 2(theta - theta_a)), the inverse of the fabric density, so that
/// chi_n = sum w fn n (x) n / sum w and chi_t = sum w ft t (x) n / sum w are the
/// orientation averages (1/2pi) int fn n(x)n and (1/2pi) int ft t(x)n:
/// f0 = tr chi_n, a_n = 2 (chi_n1 - chi_n2) / f0, a_t = 2 (chi_t1 - chi_t2) / f0
/// (chi_t symmetrised), directions the major eigenvectors. This is exact for the
/// Fourier forms above; it avoids the unweighted approximation
/// a_n ~ 2 (chi1 - chi2) / (chi1 + chi2) - a, which drops a a_n terms.
/// a >= 1 makes the Fourier fabric vanish somewhere; the weight denominator is
/// then floored at 1e-3 and the force coefficients are not meaningful.
Anisotropy anisotropy_tensor(std::span<const ContactSample> contacts);

/// Rothenburg & Bathurst (1989) stress-force-fabric relation for coaxial
/// anisotropies: (s1 - s3) / (s1 + s3) = (a + a_n + a_t) / (2 + a a_n).
/// The paper's eq. 7 prints a_n x a_t in the denominator; the derivation (the
/// trace of eq. 6 is f0 (1 + a a_n / 2) m l0) gives a a_n, implemented here.
double stress_force_fabric_estimate(double a, double a_n, double a_t);

/// Signed coefficient of an anisotropy (amp, theta) along theta_ref:
/// amp cos 2(theta - theta_ref). Equal to amp when coaxial, -amp when at 90 deg.
double coaxial(double amp, double theta, double theta_ref);

/// Eq. 7 with every coefficient projected onto theta_ref (for instance the
/// major principal stress direction) by coaxial().
double stress_force_fabric_estimate(const Anisotropy& an, double theta_ref);

/// One sector of a rose diagram over [0, 2pi).
struct RoseBin {
  double theta_lo = 0.0, theta_hi = 0.0;
  double fraction = 0.0;  ///< share of the 2N entries (each contact at theta and theta + pi)
  double mean_fn = 0.0, mean_ft = 0.0;  ///< 0 for an empty sector
  int count = 0;
};

/// Rose diagram: `bins` equal sectors over [0, 2pi), each contact entered at
/// its normal's angle and at the opposite angle, so the diagram is centrally
/// symmetric and the fractions sum to 1. bins >= 1.
std::vector<RoseBin> rose(std::span<const ContactSample> contacts, int bins);

}  // namespace breccia
