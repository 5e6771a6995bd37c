// The flexible stress boundary (boundary/flexible.hpp), measured without its
// own bookkeeping: the stress of the loads is recomputed from the forces the
// particles carry (bodies.ex, ey), and, once the assembly has settled, the
// internal stress from the contact forces (Love-Weber, centroid branches) must
// match the target. The boundary's own sxx_applied is the target by
// construction, so neither check reads it.
#include <doctest/doctest.h>

#include <algorithm>
#include <numeric>
#include <cmath>
#include <vector>

#include "boundary/advance.hpp"
#include "boundary/flexible.hpp"
#include "geom/polygon.hpp"
#include "measure/stress.hpp"
#include "scene.hpp"

using namespace breccia;

namespace {

constexpr double kSxx = 1.0e5, kSyy = 2.0e5;  // Pa, compression +: anisotropic, so xx and yy are told apart

struct Loaded {
  World w;
  FlexibleBoundary fb;
};

// 64 polygons on a loose grid, no walls, no gravity, held by the boundary
// alone; as in the biaxial test's compaction, the stress is ramped up over
// 2000 steps, the damping is the paper's and the perimeter is re-detected
// every 50 steps.
Loaded start() {
  Loaded s{test::pile(64, 5), {}};
  s.w.walls.clear();
  s.w.config.gravity = {0.0, 0.0};
  s.w.config.damp_t = 75.0;
  s.w.config.damp_r = 450.0;
  return s;
}
void advance(Loaded& s, int from, int to) {
  for (int k = from; k < to; ++k) {
    if (k % 50 == 0) detect_perimeter(s.fb, s.w);
    const double ramp = std::min(1.0, (k + 1) / 2000.0);
    s.fb.sxx = kSxx * ramp;
    s.fb.syy = kSyy * ramp;
    apply_boundary_loads(s.fb, s.w);
    step_world(s.w, 1);
  }
  apply_boundary_loads(s.fb, s.w);  // the loads at the final positions
}

// The polygon through the loaded bodies' centroids, in the boundary's order.
std::vector<Vec2> perimeter(const Loaded& s) {
  std::vector<Vec2> p;
  for (const std::int32_t i : s.fb.body) p.push_back({s.w.bodies.x[i], s.w.bodies.y[i]});
  return p;
}

}  // namespace

TEST_CASE("the loads on the perimeter particles carry the target stress") {
  Loaded s = start();
  advance(s, 0, 2500);
  const Bodies& b = s.w.bodies;
  const std::vector<Vec2> poly = perimeter(s);
  REQUIRE(poly.size() >= 8);
  const MassProps m = mass_properties(poly);
  std::vector<Vec2> points, forces;
  Vec2 total{};
  for (std::size_t i = 0; i < b.size(); ++i) {
    const Vec2 f{b.ex[i], b.ey[i]};
    if (f.x == 0.0 && f.y == 0.0) continue;
    points.push_back({b.x[i], b.y[i]});
    forces.push_back(f);
    total = total + f;
  }
  CHECK(points.size() == poly.size());  // every perimeter body is loaded, no other
  // A closed polygon's tractions sum to zero (up to rounding of ~1e4 N forces).
  CHECK(std::fabs(total.x) < 1e-9 * kSyy);
  CHECK(std::fabs(total.y) < 1e-9 * kSyy);
  const Tensor2 t = average_stress_boundary(points, forces, m.area, m.centroid);
  // The identity (1/A) sum x (x) F = sigma holds to rounding.
  CHECK(t.xx == doctest::Approx(kSxx).epsilon(1e-9));
  CHECK(t.yy == doctest::Approx(kSyy).epsilon(1e-9));
  CHECK(std::fabs(t.xy) < 1e-9 * kSyy);
}

// The contact stress (Love-Weber, centroid branches, the boundary polygon's
// area): in static equilibrium exactly the stress of the loads.
Tensor2 contact_stress(const Loaded& s) {
  const World& w = s.w;
  const Contacts& c = w.contacts;
  std::vector<ForceBranch> fc;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec2 n{c.nx[k], c.ny[k]};
    const Vec2 f = c.fn[k] * n + c.ft[k] * perp(n);  // on j
    fc.push_back({f, Vec2{w.bodies.x[c.j[k]] - w.bodies.x[c.i[k]], w.bodies.y[c.j[k]] - w.bodies.y[c.i[k]]}});
  }
  return average_stress(fc, mass_properties(perimeter(s)).area);
}

TEST_CASE("a compacted assembly carries the target stress through its contacts") {
  Loaded s = start();
  advance(s, 0, 6000);
  REQUIRE(s.w.contacts.size() > 64);  // compressed into one block
  // Re-detecting the perimeter jolts the loads, so the assembly never comes
  // to rest (measured: kinetic energy 50..300 J, the instantaneous contact
  // stress within about 15 % of the target): average 120 samples, one in the
  // middle of each detection interval.
  double xx = 0.0, yy = 0.0, xy = 0.0;
  const int samples = 120;
  for (int q = 0; q < samples; ++q) {
    advance(s, 6000 + 50 * q, 6000 + 50 * q + 25);
    const Tensor2 t = contact_stress(s);
    xx += t.xx / samples;
    yy += t.yy / samples;
    xy += 0.5 * (t.xy + t.yx) / samples;
    advance(s, 6000 + 50 * q + 25, 6000 + 50 * (q + 1));
  }
  MESSAGE("mean contact stress xx " << xx << " yy " << yy << " xy " << xy << " Pa (targets " << kSxx << ", "
                                    << kSyy << ")");
  CHECK(xx == doctest::Approx(kSxx).epsilon(0.08));
  CHECK(yy == doctest::Approx(kSyy).epsilon(0.08));
  CHECK(std::fabs(xy) < 0.08 * kSyy);
}

namespace {

// The same 64 polygons driven by the recorded boundary stage
// (boundary/advance.hpp): re-detection every 50 steps, the loads of a
// replaced perimeter fading out over the next 50.
void advance_staged(World& w, int from, int to) {
  w.boundary.active = true;
  w.boundary.redetect_every = 50;
  for (int k = from; k < to; ++k) {
    const double ramp = std::min(1.0, (k + 1) / 2000.0);
    w.boundary.flex.sxx = kSxx * ramp;
    w.boundary.flex.syy = kSyy * ramp;
    boundary_stage(w);
    step_world(w, 1);
  }
}

// The largest change of one body's load from a step to the next over a
// settled stretch, in units of kSyy x the mean grain size (the load of one
// perimeter body).
template <class Step>
double largest_load_step(World& w, int steps, Step step) {
  const double grain = std::sqrt(std::accumulate(w.bodies.area.begin(), w.bodies.area.end(), 0.0) /
                                 static_cast<double>(w.bodies.size()));
  double worst = 0.0;
  std::vector<double> ex = w.bodies.ex, ey = w.bodies.ey;
  for (int k = 0; k < steps; ++k) {
    step(k);
    for (std::size_t i = 0; i < w.bodies.size(); ++i)
      worst = std::max(worst, std::hypot(w.bodies.ex[i] - ex[i], w.bodies.ey[i] - ey[i]) / (kSyy * grain));
    ex = w.bodies.ex;
    ey = w.bodies.ey;
  }
  return worst;
}

}  // namespace

TEST_CASE("re-detecting the perimeter moves no load in a jump") {
  // Before: the loads switched to the new perimeter at once (the loop of the
  // tests above), so a body leaving it dropped its whole load in one step.
  Loaded s = start();
  advance(s, 0, 6000);
  const double before = largest_load_step(s.w, 3000, [&](int k) { advance(s, 6000 + k, 6000 + k + 1); });
  World w = start().w;
  advance_staged(w, 0, 6000);
  const double now = largest_load_step(w, 3000, [&](int k) { advance_staged(w, 6000 + k, 6000 + k + 1); });
  MESSAGE("largest load step over 3000 steps: switched " << before << ", blended " << now);
  // Measured 2.2 against 0.038. Blended, a switch moves at most 1/50 of a
  // body's load a step (0.02), the rest is the bodies' own motion.
  CHECK(before > 0.2);  // the jump this guards against
  CHECK(now < 0.06);
}
