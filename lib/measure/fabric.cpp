#include "measure/fabric.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "measure/stress.hpp"

namespace breccia {

namespace {

constexpr double kPi = std::numbers::pi;

/// Half of atan2(y, x), in (-pi/2, pi/2] (the direction of a cos 2theta, sin 2theta pair).
double half_angle(double y, double x) {
  double h = 0.5 * std::atan2(y, x);
  if (h <= -0.5 * kPi) h += kPi;
  return h;
}

/// Angle of n folded into [0, period).
double fold(Vec2 n, double period) {
  double t = std::atan2(n.y, n.x);
  if (t < 0.0) t += 2.0 * kPi;
  t = std::fmod(t, period);
  return (t >= period || t < 0.0) ? 0.0 : t;
}

int bin_of(double theta, double period, int bins) {
  const int k = static_cast<int>(std::floor(theta * bins / period));
  return std::clamp(k, 0, bins - 1);
}

Vec2 unit(Vec2 n) {
  const double l = length(n);
  return l > 0.0 ? (1.0 / l) * n : n;
}

/// Least-squares fit of y = c0 + c1 cos 2theta + c2 sin 2theta. False when
/// fewer than 3 points (three distinct angles in [0, pi) give full rank: their
/// doubled angles are distinct points on a circle, never collinear).
bool fit_second_harmonic(const std::vector<double>& theta, const std::vector<double>& y,
                         Eigen::Vector3d& c) {
  if (theta.size() < 3) return false;
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d aty = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < theta.size(); ++k) {
    const Eigen::Vector3d row(1.0, std::cos(2.0 * theta[k]), std::sin(2.0 * theta[k]));
    ata += row * row.transpose();
    aty += row * y[k];
  }
  c = ata.ldlt().solve(aty);
  return true;
}

/// Amplitude and direction of the major axis of a symmetric 2x2 deviator,
/// in the eq. 3-5 normalisation: 2 (lambda1 - lambda2).
void major(const Tensor2& t, double& amp2, double& theta) {
  const Principal p = principal(t);
  amp2 = 2.0 * (p.s1 - p.s3);
  theta = p.angle_rad;
}

}  // namespace

Anisotropy anisotropy_binned(std::span<const ContactSample> contacts, int bins) {
  if (bins < 3) throw std::invalid_argument("anisotropy_binned: bins must be >= 3");
  Anisotropy r;
  r.n = static_cast<int>(contacts.size());
  if (contacts.empty()) return r;

  std::vector<int> count(bins, 0);
  std::vector<double> sum_fn(bins, 0.0), sum_ft(bins, 0.0);
  for (const ContactSample& c : contacts) {
    const int k = bin_of(fold(c.normal, kPi), kPi, bins);
    ++count[k];
    sum_fn[k] += c.fn;
    sum_ft[k] += c.ft;
  }
  const double width = kPi / bins;
  // Averaging cos 2theta over a bin (half-width pi/bins in 2theta) scales it by sinc.
  const double sinc = std::sin(width) / width;

  // Fabric: all bins (an empty bin is a measured zero). On M >= 3 regular
  // centres the basis is orthogonal, so the fit is the discrete Fourier sum.
  double c1 = 0.0, s1 = 0.0;
  for (int k = 0; k < bins; ++k) {
    const double p = static_cast<double>(count[k]) / r.n;
    const double th = (k + 0.5) * width;
    c1 += p * std::cos(2.0 * th);
    s1 += p * std::sin(2.0 * th);
  }
  r.a = 2.0 * std::hypot(c1, s1) / sinc;
  r.theta_a = half_angle(s1, c1);

  // Forces: bin means of the occupied bins only.
  std::vector<double> th, mfn, mft;
  for (int k = 0; k < bins; ++k) {
    if (count[k] == 0) continue;
    th.push_back((k + 0.5) * width);
    mfn.push_back(sum_fn[k] / count[k]);
    mft.push_back(sum_ft[k] / count[k]);
  }
  Eigen::Vector3d gn, gt;
  if (!fit_second_harmonic(th, mfn, gn) || !fit_second_harmonic(th, mft, gt)) {
    r.f0 = 0.0;
    for (double v : mfn) r.f0 += v / mfn.size();
    return r;
  }
  r.f0 = gn[0];
  if (!(r.f0 > 0.0)) return r;
  // fn: f0 a_n cos 2(theta - theta_n) = c1 cos 2theta + c2 sin 2theta.
  r.a_n = std::hypot(gn[1], gn[2]) / (sinc * r.f0);
  r.theta_n = half_angle(gn[2], gn[1]);
  // ft: -f0 a_t sin 2(theta - theta_t) = f0 a_t sin 2theta_t cos 2theta - f0 a_t cos 2theta_t sin 2theta.
  r.a_t = std::hypot(gt[1], gt[2]) / (sinc * r.f0);
  r.theta_t = half_angle(gt[1], -gt[2]);
  return r;
}

Anisotropy anisotropy_tensor(std::span<const ContactSample> contacts) {
  Anisotropy r;
  r.n = static_cast<int>(contacts.size());
  if (contacts.empty()) return r;

  Tensor2 f;
  for (const ContactSample& c : contacts) {
    const Vec2 n = unit(c.normal);
    f.xx += n.x * n.x;
    f.xy += n.x * n.y;
    f.yy += n.y * n.y;
  }
  f.xx /= r.n;
  f.xy /= r.n;
  f.yy /= r.n;
  f.yx = f.xy;
  major(f, r.a, r.theta_a);
  r.a /= (f.xx + f.yy);  // tr F = 1 for unit normals; kept for safety

  // a cos 2(theta - theta_a) = a cos 2theta_a cos 2theta + a sin 2theta_a sin 2theta,
  // with a cos 2theta_a = 2 (Fxx - Fyy), a sin 2theta_a = 4 Fxy (tr F = 1).
  const double ac = 2.0 * (f.xx - f.yy) / (f.xx + f.yy), as = 4.0 * f.xy / (f.xx + f.yy);
  Tensor2 cn, ct;
  double wsum = 0.0;
  for (const ContactSample& c : contacts) {
    const Vec2 n = unit(c.normal), t = perp(n);
    const double dens = 1.0 + ac * (n.x * n.x - n.y * n.y) + as * (2.0 * n.x * n.y);
    const double w = 1.0 / std::max(dens, 1e-3);
    wsum += w;
    cn.xx += w * c.fn * n.x * n.x;
    cn.xy += w * c.fn * n.x * n.y;
    cn.yy += w * c.fn * n.y * n.y;
    ct.xx += w * c.ft * t.x * n.x;
    ct.xy += w * c.ft * t.x * n.y;
    ct.yx += w * c.ft * t.y * n.x;
    ct.yy += w * c.ft * t.y * n.y;
  }
  cn.yx = cn.xy;
  for (Tensor2* t : {&cn, &ct}) {
    t->xx /= wsum;
    t->xy /= wsum;
    t->yx /= wsum;
    t->yy /= wsum;
  }
  r.f0 = cn.xx + cn.yy;
  if (!(r.f0 > 0.0)) return r;
  major(cn, r.a_n, r.theta_n);
  r.a_n /= r.f0;
  major(symmetric_part(ct), r.a_t, r.theta_t);
  r.a_t /= r.f0;
  return r;
}

double stress_force_fabric_estimate(double a, double a_n, double a_t) {
  return (a + a_n + a_t) / (2.0 + a * a_n);
}

double coaxial(double amp, double theta, double theta_ref) {
  return amp * std::cos(2.0 * (theta - theta_ref));
}

double stress_force_fabric_estimate(const Anisotropy& an, double theta_ref) {
  return stress_force_fabric_estimate(coaxial(an.a, an.theta_a, theta_ref),
                                      coaxial(an.a_n, an.theta_n, theta_ref),
                                      coaxial(an.a_t, an.theta_t, theta_ref));
}

std::vector<RoseBin> rose(std::span<const ContactSample> contacts, int bins) {
  if (bins < 1) throw std::invalid_argument("rose: bins must be >= 1");
  const double width = 2.0 * kPi / bins;
  std::vector<RoseBin> out(bins);
  std::vector<double> sfn(bins, 0.0), sft(bins, 0.0);
  for (const ContactSample& c : contacts) {
    for (const Vec2 n : {c.normal, -c.normal}) {
      const int k = bin_of(fold(n, 2.0 * kPi), 2.0 * kPi, bins);
      ++out[k].count;
      sfn[k] += c.fn;
      sft[k] += c.ft;  // ft is unchanged by n -> -n (see ContactSample)
    }
  }
  const double total = 2.0 * static_cast<double>(contacts.size());
  for (int k = 0; k < bins; ++k) {
    RoseBin& b = out[k];
    b.theta_lo = k * width;
    b.theta_hi = (k + 1) * width;
    if (b.count > 0) {
      b.fraction = b.count / total;
      b.mean_fn = sfn[k] / b.count;
      b.mean_ft = sft[k] / b.count;
    }
  }
  return out;
}

}  // namespace breccia
