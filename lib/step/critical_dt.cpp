#include "step/critical_dt.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace breccia {

TimeStepCheck check_time_step(const World& w) {
  TimeStepCheck r;
  const Bodies& b = w.bodies;
  const auto n = b.size();
  if (n == 0) return r;
  std::vector<double> kt(n, 0.0), kr(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Material& m = w.materials[b.material[i]];
    const double k = std::max(m.kn, m.ks);
    kt[i] = 2.0 * k;
    kr[i] = 2.0 * k * b.radius[i] * b.radius[i];
  }
  const Bonds& d = w.bonds;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (!d.intact(k)) continue;
    const double kb = std::max(d.kn[k], d.ks[k]);
    const double ai2 = d.aix[k] * d.aix[k] + d.aiy[k] * d.aiy[k];
    const double aj2 = d.ajx[k] * d.ajx[k] + d.ajy[k] * d.ajy[k];
    kt[d.i[k]] += kb;
    kt[d.j[k]] += kb;
    kr[d.i[k]] += d.kr[k] + kb * ai2;
    kr[d.j[k]] += d.kr[k] + kb * aj2;
  }
  // A bond's shear spring acts at a lever arm and couples translation with
  // rotation; summing both terms bounds that coupled mode, which taking the
  // larger of the two would miss (tests/test_bond_critical_dt.cpp).
  double wmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (b.inv_mass[i] == 0.0) continue;
    const double wt2 = 2.0 * kt[i] * b.inv_mass[i];
    const double wr2 = 2.0 * kr[i] * b.inv_inertia[i];
    const double wi = std::sqrt(wt2 + wr2);
    if (wi > wmax) {
      wmax = wi;
      r.body = static_cast<std::int32_t>(i);
      r.rotational = wr2 > wt2;
    }
  }
  if (wmax <= 0.0) return r;
  r.dt_critical = 2.0 / wmax;
  r.ratio = w.config.dt / r.dt_critical;
  r.unsafe = r.ratio > 1.0;
  r.warn = r.ratio > w.config.dt_safety;
  if (r.unsafe || r.warn) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "time step %.3g s is %.2f x the critical step %.3g s (%s of body %d)%s", w.config.dt,
                  r.ratio, r.dt_critical, r.rotational ? "rotation" : "translation", r.body,
                  r.unsafe ? ": unstable, reduce dt" : ": above the safe fraction");
    r.message = buf;
  }
  return r;
}

double derived_time_step(const World& w, double fraction) {
  if (!(fraction > 0.0 && fraction <= 1.0))
    throw std::invalid_argument("time step fraction " + std::to_string(fraction) + " is not in (0, 1]");
  const TimeStepCheck c = check_time_step(w);
  if (!(c.dt_critical > 0.0))
    throw std::invalid_argument("no critical time step: the world has no movable body held by a spring");
  const double dt = fraction * c.dt_critical;
  const std::string err = dt_error(dt);
  if (!err.empty()) throw std::invalid_argument("derived time step: " + err);
  return dt;
}

}  // namespace breccia
