// The e-log sigma_v curve of an oedometer test (docs/model.md section 10):
// the yield stress by the maximum curvature of e against log10 sigma_v, the
// compression index C_c of the normal compression line past it and the
// swelling index C_s of the unloading, each a least-squares slope with its R^2.
#pragma once
#include <span>

namespace breccia {

struct SlopeFit {
  double index = 0.0;          ///< minus the slope de / dlog10 sigma (C_c, C_s: positive)
  double r2 = 0.0;
  double from = 0.0, to = 0.0;  ///< the stress range fitted, Pa
  int points = 0;
  bool ok = false;             ///< false: fewer than 2 points
};

struct CompressionCurve {
  int yield_point = -1;        ///< index into the loading points; -1: none (fewer than 3, or no steepening)
  double yield_stress = 0.0;   ///< Pa
  double curvature = 0.0;      ///< the largest curvature, 1 / decade
  SlopeFit cc, cs;
};

/// The curvature of the polyline (x, y) at interior point k, x = log10 sigma:
/// y'' / (1 + y'^2)^(3/2), y' the mean of the slopes on either side and y''
/// their difference over half the span. Negative where the curve steepens downwards.
double polyline_curvature(std::span<const double> x, std::span<const double> y, std::size_t k);

/// Minus the least-squares slope of e against log10 sigma (sigma > 0, Pa).
SlopeFit slope_fit(std::span<const double> sigma, std::span<const double> e);

/// The loading points (sigma rising, Pa) and the unloading ones (from the
/// largest stress down; may be empty). The yield point is the interior
/// loading point of the largest downward curvature of e against log10
/// sigma (none below 1e-6 per decade: a straight line); C_c is fitted over the loading points from it on (at least 2),
/// C_s over the unloading points with the largest loading point first.
CompressionCurve analyse_compression(std::span<const double> load_sigma, std::span<const double> load_e,
                                     std::span<const double> unload_sigma, std::span<const double> unload_e);

}  // namespace breccia
