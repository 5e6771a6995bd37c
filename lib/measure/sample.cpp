#include "measure/sample.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "geom/polygon.hpp"
#include "measure/balance.hpp"
#include "measure/breakage.hpp"
#include "measure/coordination.hpp"

namespace breccia {

Fragments world_fragments(const World& w) {
  std::vector<std::pair<int, int>> intact;
  for (std::size_t b = 0; b < w.bonds.size(); ++b)
    if (w.bonds.intact(b)) intact.emplace_back(w.bonds.i[b], w.bonds.j[b]);
  return find_fragments(static_cast<int>(w.bodies.size()), intact);
}

std::vector<ContactSample> fragment_contact_samples(const World& w, const Fragments& fr) {
  std::vector<ContactSample> out;
  const Contacts& c = w.contacts;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (!(c.fn[k] > 0.0) || fr.label[c.i[k]] == fr.label[c.j[k]]) continue;
    out.push_back({Vec2{c.nx[k], c.ny[k]}, c.fn[k], c.ft[k]});
  }
  return out;
}

Tensor2 internal_stress(const World& w, double area) {
  std::vector<ForceBranch> fb;
  const Bodies& b = w.bodies;
  const Contacts& c = w.contacts;
  fb.reserve(c.size() + w.bonds.size() + w.wall_contacts.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec2 n{c.nx[k], c.ny[k]};
    const Vec2 f = c.fn[k] * n + c.ft[k] * perp(n);  // on j
    fb.push_back({f, Vec2{b.x[c.j[k]] - b.x[c.i[k]], b.y[c.j[k]] - b.y[c.i[k]]}});
  }
  const Bonds& d = w.bonds;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (!d.intact(k)) continue;
    const std::int32_t i = d.i[k], j = d.j[k];
    Vec2 n = rotate({b.qc[i], b.qs[i]}, {d.nix[k], d.niy[k]}) + rotate({b.qc[j], b.qs[j]}, {d.njx[k], d.njy[k]});
    n = (1.0 / length(n)) * n;
    const Vec2 f = -(d.fn[k] * n + d.fs[k] * perp(n));  // on j (bond_law.hpp)
    fb.push_back({f, Vec2{b.x[j] - b.x[i], b.y[j] - b.y[i]}});
  }
  const WallContacts& wc = w.wall_contacts;
  for (std::size_t k = 0; k < wc.size(); ++k) {
    const Vec2 n{wc.nx[k], wc.ny[k]};
    const Vec2 on_body = wc.fn[k] * n + wc.ft[k] * perp(n);
    const std::int32_t i = wc.body[k];
    // The wall as body B at the contact point (measure/stress.hpp).
    fb.push_back({-on_body, Vec2{wc.px[k] - b.x[i], wc.py[k] - b.y[i]}});
  }
  return average_stress(fb, area);
}


Sample measure_sample(const World& w, const SampleGeometry& g) {
  Sample s;
  s.step = w.step;
  s.time = w.time;
  s.geom = g;
  s.s1_boundary = std::max(g.sxx_boundary, g.syy_boundary);
  s.s3_boundary = std::min(g.sxx_boundary, g.syy_boundary);
  s.sin_phi_boundary = sin_phi_mobilised(s.s1_boundary, s.s3_boundary);
  const double sa = g.stress_area > 0.0 ? g.stress_area : g.area;
  if (sa > 0.0) {
    s.stress = internal_stress(w, sa);
    const Principal p = principal(s.stress);
    s.s1 = p.s1;
    s.s3 = p.s3;
    s.stress_angle = p.angle_rad;
    s.sin_phi = sin_phi_mobilised(p.s1, p.s3);
  }
  const Fragments fr = world_fragments(w);
  s.fragments = fr.count;
  // Coordination over fragments, force-carrying unbonded contacts only.
  std::vector<std::pair<int, int>> sub;
  for (std::size_t k = 0; k < w.contacts.size(); ++k)
    if (w.contacts.fn[k] > 0.0) sub.emplace_back(w.contacts.i[k], w.contacts.j[k]);
  const auto fc = fragment_contacts(fr, sub);
  // A pair of fragments touching at several sub-particles is one contact.
  const Coordination co = coordination(CoordInput{fr.count, fc}, 2, true);
  s.z = co.z;
  s.z_no_rattlers = co.z_no_rattlers;
  s.contacts = co.contacts;
  s.rattlers = co.rattlers;
  const auto cs = fragment_contact_samples(w, fr);
  if (cs.size() >= 4) {
    s.aniso = anisotropy_binned(cs, 18);
    s.eq7 = stress_force_fabric_estimate(s.aniso, s.stress_angle);
  }
  std::vector<BondStatus> st;
  int n_base = 0;
  for (const auto b : w.bodies.base) n_base = std::max(n_base, b + 1);
  for (std::size_t k = 0; k < w.bonds.size(); ++k)
    st.push_back({w.bonds.base[k], static_cast<int>(w.bonds.mode[k]), !w.bonds.intact(k)});
  const BreakageSummary bs = summarise_breakage(st, n_base);
  s.bonds_broken_pct = bs.bonds ? bs.percent_broken() : 0.0;
  s.particles_broken_pct = n_base ? bs.percent_bases_broken() : 0.0;
  s.breaks_tension = bs.tension;
  s.breaks_compression = bs.compression;
  s.breaks_shear = bs.shear;
  const Bodies& b = w.bodies;
  double ke = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i)
    ke += 0.5 * b.mass[i] * (b.vx[i] * b.vx[i] + b.vy[i] * b.vy[i]) + 0.5 * b.inertia[i] * b.w[i] * b.w[i];
  s.kinetic_energy = ke;
  s.max_overlap_rel = w.stats.max_depth_rel;
  s.mean_overlap_rel = w.stats.mean_depth_rel;
  s.unbalanced = unbalanced_ratio(w);
  return s;
}

std::string sample_csv_header() {
  return "step,time_s,stage,axial_strain,volumetric_strain,width_m,height_m,area_m2,"
         "sxx_boundary_pa,syy_boundary_pa,sin_phi_boundary,"
         "sxx_pa,syy_pa,sxy_pa,s1_pa,s3_pa,sin_phi,stress_angle_rad,"
         "z,z_no_rattlers,contacts,rattlers,fragments,"
         "fabric_a,fabric_theta_rad,a_n,a_t,eq7,"
         "bonds_broken_pct,particles_broken_pct,breaks_tension,breaks_compression,breaks_shear,"
         "kinetic_energy_j,max_overlap_rel,mean_overlap_rel,unbalanced";
}

std::string sample_csv_row(const Sample& s) {
  char buf[1024];
  const auto& g = s.geom;
  std::snprintf(buf, sizeof buf,
                "%lld,%.9g,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g,"
                "%.6g,%.6g,%d,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%d,%d,%.6g,%.6g,%.6g,%.4g",
                static_cast<long long>(s.step), s.time, g.stage, g.axial_strain, g.volumetric_strain, g.width,
                g.height, g.area, g.sxx_boundary, g.syy_boundary, s.sin_phi_boundary, s.stress.xx, s.stress.yy,
                0.5 * (s.stress.xy + s.stress.yx), s.s1, s.s3, s.sin_phi, s.stress_angle, s.z, s.z_no_rattlers,
                s.contacts, s.rattlers, s.fragments, s.aniso.a, s.aniso.theta_a, s.aniso.a_n, s.aniso.a_t, s.eq7,
                s.bonds_broken_pct, s.particles_broken_pct, s.breaks_tension, s.breaks_compression,
                s.breaks_shear, s.kinetic_energy, s.max_overlap_rel, s.mean_overlap_rel, s.unbalanced);
  return buf;
}

}  // namespace breccia
