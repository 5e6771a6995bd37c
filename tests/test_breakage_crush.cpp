// A bonded particle crushed between two velocity-controlled platens: it
// breaks, its fragments are found, and no fragment tunnels through another.
//
// No-tunnelling bound. The contact law gives Fn = kn delta (docs/model.md section
// 2), so a contact's depth is its normal force over kn. After a break the
// fragments are pressed together only through the platens: quasi-statically a
// fragment-fragment contact carries at most the platen force P divided by the
// cosine of its normal's angle to the loading axis (a wedge; we allow angles
// up to 60 degrees, factor 2), and a break transfers load suddenly (a step
// load on a lightly damped spring peaks at twice its static value, factor 2).
// So depth <= 4 P_max / kn, with P_max the largest platen force seen up to
// that step. Tunnelling would need depths of the order of the fragment size;
// the depth relative to the smaller body's equivalent diameter is checked too.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "geom/generate.hpp"
#include "geom/polygon.hpp"
#include "geom/rng.hpp"
#include "geom/split.hpp"
#include "measure/sample.hpp"
#include "step/build.hpp"

using namespace breccia;

TEST_CASE("a particle crushed between two platens breaks into fragments that do not tunnel") {
  World w;
  Material mat{};  // kn = ks = 2e7 N/m, mu = 0.5
  const auto m = add_material(w, mat);
  // Weak bonds (sigma_t = 1e5 Pa, Table 2 ratios): failure loads ~ 1e4 N,
  // contact depths ~ 1e4 / 2e7 = 5e-4 m = 0.5 % of the 0.1 m particle.
  const double st = 1e5;
  const auto s = add_bond_strength(w, BondStrength{st, 10.0 * st, 75.0 / 35.0 * st, 1.6});
  Rng rng{2024, 3};
  const auto base = random_angular_polygon(rng, 7, 9, 0.1);
  const auto parts = split_voronoi(base, 5, rng);
  REQUIRE(parts.size() == 5);
  BondSpec spec;
  spec.strength = s;
  add_base_particle(w, parts, m, spec);
  const auto nbonds = w.bonds.size();
  REQUIRE(nbonds >= 4);
  double ylo = 1e9, yhi = -1e9;
  for (const auto& v : base) {
    ylo = std::fmin(ylo, v.y);
    yhi = std::fmax(yhi, v.y);
  }
  const double height = yhi - ylo;
  // Platens: bottom (normal +y) and top (normal -y), touching the particle,
  // closing at 0.02 m/s each (loading time to failure ~ 10 ms, ~ 30 periods
  // of the particle's contact oscillation: quasi-static).
  for (int k = 0; k < 2; ++k) {
    Wall q;
    q.normal = k == 0 ? Vec2{0.0, 1.0} : Vec2{0.0, -1.0};
    q.offset = k == 0 ? ylo : -yhi;
    q.velocity = 0.02;
    q.material = m;
    q.length = 0.1;
    w.walls.push_back(q);
  }
  w.config.dt = 2e-5;
  w.config.damp_t = 200.0;  // about 0.05 of critical in the contact modes, like the paper's series B
  w.config.damp_r = 200.0;

  double pmax = 0.0, worst_ratio = 0.0, worst_rel = 0.0;
  int steps_with_contact = 0;
  std::int64_t first_break = -1;
  int fragments_at_end = 0;
  // Close the platens by 10 % of the height.
  const int steps = static_cast<int>(0.10 * height / (2.0 * 0.02) / w.config.dt);
  for (int n = 0; n < steps; ++n) {
    step_world(w);
    pmax = std::fmax(pmax, std::fmax(std::fabs(w.walls[0].force_n), std::fabs(w.walls[1].force_n)));
    if (first_break < 0 && !w.breaks.empty()) first_break = w.step;
    if (first_break < 0) continue;
    // After the first break: every fragment-fragment contact within the bound.
    for (std::size_t k = 0; k < w.contacts.size(); ++k) {
      worst_ratio = std::fmax(worst_ratio, w.contacts.depth[k] / (4.0 * pmax / mat.kn));
    }
    worst_rel = std::fmax(worst_rel, w.stats.max_depth_rel);
    if (w.contacts.size() > 0) ++steps_with_contact;
  }
  REQUIRE(first_break >= 0);
  const Fragments fr = world_fragments(w);
  fragments_at_end = fr.count;
  INFO("first break at step " << first_break << ", breaks " << w.breaks.size() << ", fragments "
                              << fragments_at_end << ", P_max " << pmax << " N");
  CHECK(fragments_at_end > 1);
  CHECK(fragments_at_end <= static_cast<int>(parts.size()));
  // Every broken bond has an event, and the fragments are exactly the
  // components of the bonds still intact (checked by hand: union of labels).
  std::size_t broken = 0;
  for (std::size_t b = 0; b < w.bonds.size(); ++b) {
    if (!w.bonds.intact(b)) ++broken;
    else CHECK(fr.label[w.bonds.i[b]] == fr.label[w.bonds.j[b]]);
  }
  CHECK(broken == w.breaks.size());
  for (const BreakEvent& e : w.breaks) {
    CHECK(e.mode != BreakMode::none);
    CHECK(e.base == 0);
  }
  // Canonical labels 0..count-1.
  CHECK(*std::max_element(fr.label.begin(), fr.label.end()) == fragments_at_end - 1);
  // No tunnelling: depths within the load-derived bound, and small relative
  // to the bodies (4 P_max / kn over the smallest part's diameter).
  double dmin = 1e9;
  for (std::size_t i = 0; i < w.bodies.size(); ++i) dmin = std::fmin(dmin, equivalent_diameter(w.bodies.area[i]));
  CHECK(steps_with_contact > 100);  // the fragments did press on each other
  CHECK(worst_ratio <= 1.0);
  CHECK(worst_rel <= 4.0 * pmax / mat.kn / dmin);
  CHECK(worst_rel < 0.05);
  // The platens are still apart and all bodies between them.
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    CHECK(w.bodies.y[i] > w.walls[0].offset);
    CHECK(w.bodies.y[i] < -w.walls[1].offset);
  }
}
