// Deterministic elementary functions: sin, cos, atan2 (and exp, log for
// log-uniform gradations) from +, -, *, / and exact bit operations only, so
// that generated geometry and output angles are the same bits with any libm
// or compiler (docs/determinism.md). Errors are within 1 ulp for sin, cos,
// exp and log and 2 ulp for atan2 (tests/test_polygon.cpp measures them
// against long-double libm); the time step needs none of these (rotations are
// kept as Rot), they serve generation, set-up and output.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>

namespace breccia {
namespace trig_detail {

// pi/2 in three 33-bit pieces (Cody-Waite): k * piece is exact for k < 2^20.
inline constexpr double kPio2_1 = 0x1.921fb544p+0;
inline constexpr double kPio2_2 = 0x1.0b4611a6p-34;
inline constexpr double kPio2_3 = 0x1.3198a2ep-69;
inline constexpr double kPio2Hi = 0x1.921fb54442d18p+0;  // pi/2 = hi + lo
inline constexpr double kPio2Lo = 0x1.1a62633145c07p-54;
inline constexpr double kPiHi = 0x1.921fb54442d18p+1;
inline constexpr double kPiLo = 0x1.1a62633145c07p-53;
inline constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
inline constexpr double kTwoPi = 0x1.921fb54442d18p+2;
// Above this |x| the 33-bit pieces are no longer exact: first take fmod by the
// double 2 pi (exact), whose error x * 3.9e-17 stays inside 4e-16 |x|.
inline constexpr double kBigArgument = 0x1p19;

// 1/n! as correctly rounded quotients of exact doubles (n! is exact to 22!).
inline constexpr double inv_factorial(int n) {
  double f = 1.0;
  for (int k = 2; k <= n; ++k) f *= k;
  return 1.0 / f;
}

// sin(x + y) for |x| <= pi/4, |y| << ulp(x): Taylor to x^19 (remainder below
// 1e-22 at pi/4), in the fdlibm arrangement that keeps the leading x exact.
inline double sin_kernel(double x, double y) {
  const double z = x * x, v = z * x;
  double r = inv_factorial(19);
  r = inv_factorial(17) - z * r;
  r = inv_factorial(15) - z * r;
  r = inv_factorial(13) - z * r;
  r = inv_factorial(11) - z * r;
  r = inv_factorial(9) - z * r;
  r = inv_factorial(7) - z * r;
  r = inv_factorial(5) - z * r;  // r = 1/5! - z/7! + ...
  return x - ((z * (0.5 * y - v * r) - y) - v * (-inv_factorial(3)));
}

// cos(x + y) for |x| <= pi/4: 1 - z/2 split so that 1 - z/2 rounds only once.
inline double cos_kernel(double x, double y) {
  const double z = x * x;
  double r = inv_factorial(20);
  r = inv_factorial(18) - z * r;
  r = inv_factorial(16) - z * r;
  r = inv_factorial(14) - z * r;
  r = inv_factorial(12) - z * r;
  r = inv_factorial(10) - z * r;
  r = inv_factorial(8) - z * r;
  r = inv_factorial(6) - z * r;
  r = z * (inv_factorial(4) - z * r);  // z/4! - z^2/6! + ...
  const double hz = 0.5 * z, w = 1.0 - hz;
  return w + (((1.0 - w) - hz) + (z * r - x * y));
}

// x = k pi/2 + (hi + lo), |hi + lo| <= pi/4 (about); returns k mod 4.
inline int reduce_pio2(double x, double& hi, double& lo) {
  if (std::fabs(x) >= kBigArgument) x = std::fmod(x, kTwoPi);
  const double k = std::floor(x * kTwoOverPi + 0.5);
  const double y = x - k * kPio2_1;  // exact: both terms are close (Sterbenz)
  const double w = k * kPio2_2;      // exact
  // Two-sum keeps the rounding error of y - w.
  const double s = y - w;
  const double bb = s - y;
  const double err = (y - (s - bb)) + (-w - bb);
  hi = s;
  lo = err - k * kPio2_3;
  // Renormalise so that lo is below half an ulp of hi.
  const double t = hi + lo;
  lo = lo - (t - hi);
  hi = t;
  const std::int64_t q = static_cast<std::int64_t>(k);
  return static_cast<int>(q & 3);
}

// atan(j/8) = hi + lo for j = 0..8 (computed to 300 bits).
inline constexpr double kAtanHi[9] = {0.0,
                                      0x1.fd5ba9aac2f6ep-4,
                                      0x1.f5b75f92c80ddp-3,
                                      0x1.6f61941e4def1p-2,
                                      0x1.dac670561bb4fp-2,
                                      0x1.1e00babdefeb4p-1,
                                      0x1.4978fa3269ee1p-1,
                                      0x1.700a7c5784634p-1,
                                      0x1.921fb54442d18p-1};
inline constexpr double kAtanLo[9] = {0.0,
                                      -0x1.cd37686760c17p-59,
                                      0x1.8ab6e3cf7afbdp-57,
                                      -0x1.c63aae6f6e918p-56,
                                      0x1.a2b7f222f65e2p-56,
                                      -0x1.928df287a668fp-58,
                                      0x1.2419a87f2a458p-56,
                                      -0x1.8c34d25aadef6p-56,
                                      0x1.1a62633145c07p-55};

// atan(a) for 0 <= a <= 1: a = c + (a - c) with c = j/8 <= a the eighth
// below, so the reduced argument u = (a - c)/(1 + a c) is in [0, 1/8) and adds
// to atan(c) without cancellation; ten Taylor terms reach 1e-21.
inline double atan01(double a) {
  const int j = static_cast<int>(a * 8.0);
  const double c = j * 0.125;
  const double u = (a - c) / (1.0 + a * c);  // a - c is exact (Sterbenz)
  const double z = u * u;
  double p = 1.0 / 21.0;
  p = 1.0 / 19.0 - z * p;
  p = 1.0 / 17.0 - z * p;
  p = 1.0 / 15.0 - z * p;
  p = 1.0 / 13.0 - z * p;
  p = 1.0 / 11.0 - z * p;
  p = 1.0 / 9.0 - z * p;
  p = 1.0 / 7.0 - z * p;
  p = 1.0 / 5.0 - z * p;
  p = 1.0 / 3.0 - z * p;
  const double t = u - u * z * p;  // atan(u)
  return kAtanHi[j] + (kAtanLo[j] + t);
}

}  // namespace trig_detail

/// sin(x), x in radians; within about 1 ulp of the exact value for any x with
/// |x| < 2^19 (then error <= 4e-16 |x|).
inline double det_sin(double x) {
  using namespace trig_detail;
  if (!std::isfinite(x)) return x - x;  // NaN for inf and NaN
  if (std::fabs(x) <= 0x1.921fb54442d18p-1) return sin_kernel(x, 0.0);
  double hi, lo;
  switch (reduce_pio2(x, hi, lo)) {
    case 0: return sin_kernel(hi, lo);
    case 1: return cos_kernel(hi, lo);
    case 2: return -sin_kernel(hi, lo);
    default: return -cos_kernel(hi, lo);
  }
}

/// cos(x), x in radians; accuracy as det_sin.
inline double det_cos(double x) {
  using namespace trig_detail;
  if (!std::isfinite(x)) return x - x;
  if (std::fabs(x) <= 0x1.921fb54442d18p-1) return cos_kernel(x, 0.0);
  double hi, lo;
  switch (reduce_pio2(x, hi, lo)) {
    case 0: return cos_kernel(hi, lo);
    case 1: return -sin_kernel(hi, lo);
    case 2: return -cos_kernel(hi, lo);
    default: return sin_kernel(hi, lo);
  }
}

/// Angle of the vector (x, y) in (-pi, pi], radians, with the C library's
/// conventions for signed zeros and infinities; within 2 ulp.
inline double det_atan2(double y, double x) {
  using namespace trig_detail;
  if (std::isnan(x) || std::isnan(y)) return x + y;
  const double ax = std::fabs(x), ay = std::fabs(y);
  double t;  // atan2(|y|, |x|) in [0, pi/2]
  if (ay == 0.0 && ax == 0.0) {
    t = 0.0;
  } else if (std::isinf(ax) && std::isinf(ay)) {
    t = 0.5 * kPio2Hi;
  } else if (ay <= ax) {
    t = atan01(ay / ax);
  } else {
    t = kPio2Hi - (atan01(ax / ay) - kPio2Lo);
  }
  if (std::signbit(x)) t = kPiHi - (t - kPiLo);
  return std::signbit(y) ? -t : t;
}

/// e^x; about 1 ulp. Overflows to +inf above 709.78, underflows to 0.
inline double det_exp(double x) {
  if (std::isnan(x)) return x;
  if (x > 709.8) return std::numeric_limits<double>::infinity();
  if (x < -745.2) return 0.0;
  constexpr double kLn2Hi = 0x1.62e42feep-1;  // 32 bits: k * hi exact
  constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;
  constexpr double kInvLn2 = 0x1.71547652b82fep+0;
  const double k = std::floor(x * kInvLn2 + 0.5);
  const double hi = x - k * kLn2Hi, lo = k * kLn2Lo;
  const double r = hi - lo;  // |r| <= 0.35
  // Taylor to r^17 (remainder below 1e-24), kept as 1 + r + r^2 q.
  double q = trig_detail::inv_factorial(17);
  for (int n = 16; n >= 2; --n) q = trig_detail::inv_factorial(n) + r * q;
  const double e = 1.0 + (r + r * r * q);
  // Scale in two steps so that 2^k itself never overflows or underflows.
  const int ki = static_cast<int>(k);
  return std::ldexp(std::ldexp(e, ki / 2), ki - ki / 2);
}

/// Natural logarithm; about 1 ulp. NaN below 0, -inf at 0.
inline double det_log(double x) {
  if (std::isnan(x) || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  constexpr double kLn2Hi = 0x1.62e42feep-1;
  constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;
  int e;
  double m = std::frexp(x, &e);  // x = m 2^e, m in [0.5, 1), exact
  if (m < 0x1.6a09e667f3bcdp-1) {  // sqrt(1/2): keep m in [0.707, 1.414)
    m *= 2.0;
    --e;
  }
  // log m = 2 atanh(s), s = (m - 1)/(m + 1), |s| <= 0.172: series to s^25.
  const double f = m - 1.0;  // exact
  const double s = f / (m + 1.0);
  const double z = s * s;
  double p = 1.0 / 25.0;
  for (int n = 23; n >= 3; n -= 2) p = 1.0 / n + z * p;
  // 2s = f - s f, written so that the leading f is exact.
  const double log_m = f - (s * f - 2.0 * s * z * p);
  return e * kLn2Hi + (log_m + e * kLn2Lo);
}

}  // namespace breccia
