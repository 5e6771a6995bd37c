// The fractal dimension of a set of fragment sizes (docs/model.md section 10):
// in a fractal set the number of fragments of size d or more goes as
// N(>= d) ~ d^-D (Turcotte 1986, JGR 91(B2)); D is minus the least-squares
// slope of ln N(>= d) against ln d.
#pragma once
#include <span>

namespace breccia {

struct FractalFit {
  double dimension = 0.0;  ///< D
  double r2 = 0.0;         ///< of the fit of ln N against ln d
  int points = 0;          ///< distinct sizes fitted
  bool ok = false;         ///< false: fewer than 3 distinct positive sizes
};

/// Each distinct diameter d (m, > 0; others are skipped) with N = the number
/// of diameters >= d, fitted as ln N = c - D ln d.
FractalFit fractal_dimension(std::span<const double> diameters);

}  // namespace breccia
