// Grading curves and breakage indices from them (docs/model.md section 6). In 2D
// the mass fraction is the area fraction (uniform density, unit thickness).
#pragma once
#include <span>
#include <vector>

namespace breccia {

/// One fragment: equivalent diameter (m) and area (m^2).
struct GradingItem {
  double diameter = 0.0;
  double area = 0.0;
};

/// Percent passing (0..100) by area at each sieve size, sizes ascending.
struct GradingCurve {
  std::vector<double> sizes;
  std::vector<double> percent_passing;
};

/// count sieve sizes from d_min to d_max (both included), equally spaced in
/// log10 d. d_max > d_min > 0, count >= 2; else std::invalid_argument.
std::vector<double> log_spaced_sieves(double d_min, double d_max, int count);

/// Percent of the total area in items with diameter < size (strictly finer:
/// an item exactly at a sieve size is retained on it). sizes: positive,
/// strictly ascending (else std::invalid_argument). No area: all zero.
/// The largest sieve should pass every item (100%) for the indices below.
GradingCurve grading_curve(std::span<const GradingItem> items, std::span<const double> sizes);

/// Marsal's breakage factor B_g, percent (Marsal 1967, Proc. 3rd Panamerican
/// Conf. SMFE; also Lade, Yamamuro & Bopp 1996, JGE 122(4)): with W_k the
/// percentage retained on sieve k (between sieve k and the next larger one; the
/// largest sieve holds all above it, and the pan below the smallest sieve counts
/// as one more "sieve"), B_g = sum_k max(0, W_k,before - W_k,after).
/// Curves must share their sizes (else std::invalid_argument).
double marsal_bg(const GradingCurve& before, const GradingCurve& after);

/// Hardin (1985, JGE 111(10)) with the cutoff d_cut in place of the 0.074 mm
/// (No. 200 sieve) of the original: breakage potential of a size D is
/// b_p = log10(D / d_cut) for D > d_cut, else 0; B_p = int b_p df over the
/// original curve (f = fraction passing), which by parts is
/// int_{d_cut}^{d_max} (1 - f_before(d)) dlog10 d: the area between the
/// original curve, the line f = 1 and the line d = d_cut on a log10 d axis.
/// B_t = B_p(before) - B_p(after) = int_{d_cut}^{d_max} (f_after - f_before) dlog10 d,
/// the area between the curves right of the cutoff. B_r = B_t / B_p (0..1).
/// The curves are taken as linear in log10 d between sieves; d_max is the
/// largest sieve (so it must pass everything). Units of B_t, B_p: log10
/// decades x fraction. d_cut must lie within [sizes.front(), sizes.back()].
double hardin_potential_breakage(const GradingCurve& curve, double d_cut);
double hardin_total_breakage(const GradingCurve& before, const GradingCurve& after, double d_cut);
/// B_r = B_t / B_p(before); 0 when B_p = 0.
double hardin_br(const GradingCurve& before, const GradingCurve& after, double d_cut);

/// The fractal grading of Einav (2007, JMPS 55(6)) on the given sieves: the
/// fraction passing F_u(d) = (d^a - d_m^a) / (d_M^a - d_m^a), d_m and d_M
/// the first and last sieve, a = (space dimension) - D the exponent of the
/// mass passing (Einav: 3 - 2.5 = 0.5 in 3D). a > 0, else std::invalid_argument.
GradingCurve fractal_grading(std::span<const double> sizes, double exponent);

/// Einav's relative breakage B_r* = int (F - F_0) / int (F_u - F_0) over
/// [d_cut, d_max] on a log10 d axis (the integrals of hardin_total_breakage):
/// how far the grading has gone from the initial F_0 towards the ultimate
/// F_u. 0 when F_u is F_0.
double einav_br(const GradingCurve& initial, const GradingCurve& current, const GradingCurve& ultimate,
                double d_cut);

}  // namespace breccia
