// Splitting + bonds: add_base_particle on Voronoi and chord splits of random
// polygons, k = 2..8, against an independent computation of the shared edges.
//
// Independent shared edge: two convex parts with disjoint interiors meet in a
// convex set (the intersection of their closures), a segment or a point, whose
// end points are vertices of one part or the other. So the common segment is
// spanned by the farthest-apart pair among {vertices of a on b's boundary} U
// {vertices of b on a's boundary}. (shared_edges instead matches collinear,
// opposite edges; this test does not call it.)
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "geom/generate.hpp"
#include "geom/polygon.hpp"
#include "geom/rng.hpp"
#include "geom/split.hpp"
#include "step/build.hpp"

using namespace breccia;

namespace {

using Poly = std::vector<Vec2>;
using Parts = std::vector<Poly>;

double seg_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 e = b - a;
  double t = dot(p - a, e) / dot(e, e);
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return length(p - (a + t * e));
}

bool on_boundary(Vec2 p, const Poly& q, double tol) {
  for (std::size_t k = 0; k < q.size(); ++k)
    if (seg_distance(p, q[k], q[(k + 1) % q.size()]) <= tol) return true;
  return false;
}

struct Common {
  double len = 0.0;
  Vec2 p0, p1;
};

Common common_segment(const Poly& a, const Poly& b, double tol) {
  std::vector<Vec2> pts;
  for (const Vec2 v : a)
    if (on_boundary(v, b, tol)) pts.push_back(v);
  for (const Vec2 v : b)
    if (on_boundary(v, a, tol)) pts.push_back(v);
  Common c;
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (std::size_t j = i + 1; j < pts.size(); ++j)
      if (length(pts[j] - pts[i]) > c.len) c = {length(pts[j] - pts[i]), pts[i], pts[j]};
  return c;
}

struct Case {
  const char* method;
  Parts (*split)(std::span<const Vec2>, int, Rng&);
};

}  // namespace

TEST_CASE("add_base_particle: one bond per shared edge above the threshold, Lb = edge, anchors at its midpoint") {
  const Case cases[] = {{"voronoi", split_voronoi}, {"chords", split_chords}};
  int total_bonds = 0, total_skipped = 0, polygons = 0;
  for (const Case& cs : cases)
    for (int k = 2; k <= 8; ++k)
      for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        Rng rng{1000 * seed + static_cast<std::uint64_t>(k), 7};
        const Poly base = random_angular_polygon(rng, 5, 12, 0.1);
        const Parts parts = cs.split(base, k, rng);
        REQUIRE(check_tiling(base, parts).empty());
        ++polygons;
        // A large threshold (0.2 of the base size) on some seeds so that both
        // sides of it are exercised; the default 0.05 on the others.
        BondSpec spec;
        spec.min_edge_fraction = seed % 3 == 0 ? 0.2 : 0.05;
        spec.lambda = 2.0 + 0.5 * static_cast<double>(seed);
        World w;
        Material mat{};
        mat.ks = 1.5e7;  // kn != ks: the bond springs follow each
        const auto m = add_material(w, mat);
        add_bond_strength(w, BondStrength{});
        add_bond_strength(w, BondStrength{1e6, 1e7, 2e6, 1.0});
        spec.strength = 1;
        const auto first = add_base_particle(w, parts, m, spec);
        REQUIRE(first == 0);
        REQUIRE(w.bodies.size() == parts.size());
        double area = 0.0;
        for (const Poly& p : parts) area += mass_properties(p).area;
        const double threshold = spec.min_edge_fraction * equivalent_diameter(area);
        // Vertices on a boundary: within 1e-9 of the base size (the splitter's
        // arithmetic is exact to ~1e-15 m here).
        const double tol = 1e-9 * 0.1;
        std::vector<int> bond_of(parts.size() * parts.size(), -1);
        for (std::size_t q = 0; q < w.bonds.size(); ++q) {
          const int i = w.bonds.i[q], j = w.bonds.j[q];
          REQUIRE(i < j);
          REQUIRE(bond_of[i * parts.size() + j] == -1);  // one bond per pair
          bond_of[i * parts.size() + j] = static_cast<int>(q);
        }
        int expected = 0;
        for (std::size_t a = 0; a < parts.size(); ++a)
          for (std::size_t b = a + 1; b < parts.size(); ++b) {
            const Common c = common_segment(parts[a], parts[b], tol);
            const int q = bond_of[a * parts.size() + b];
            INFO(cs.method << " k=" << k << " seed=" << seed << " parts " << a << "," << b << " common "
                           << c.len << " threshold " << threshold);
            if (c.len <= threshold) {
              CHECK(q == -1);
              if (c.len > 0.0) ++total_skipped;
              continue;
            }
            ++expected;
            REQUIRE(q >= 0);
            const auto& d = w.bonds;
            // Lb equals the common segment's length (1e-12 relative: both are
            // differences of the same vertex coordinates).
            CHECK(d.length[q] == doctest::Approx(c.len).epsilon(1e-12));
            const Vec2 mid = 0.5 * (c.p0 + c.p1);
            const Vec2 xi{w.bodies.x[a], w.bodies.y[a]}, xj{w.bodies.x[b], w.bodies.y[b]};
            // Bodies start at angle 0: frames are translations of the world.
            CHECK(w.bodies.qc[a] == 1.0);
            CHECK(w.bodies.qs[a] == 0.0);
            // Anchors at the midpoint in both frames (1e-12 of the size).
            CHECK(length(xi + Vec2{d.aix[q], d.aiy[q]} - mid) <= 1e-12 * 0.1 + 1e-15);
            CHECK(length(xj + Vec2{d.ajx[q], d.ajy[q]} - mid) <= 1e-12 * 0.1 + 1e-15);
            // Normal: unit, perpendicular to the edge, from i to j, the same in both frames.
            const Vec2 ni{d.nix[q], d.niy[q]}, nj{d.njx[q], d.njy[q]};
            CHECK(length(ni) == doctest::Approx(1.0).epsilon(1e-14));
            CHECK(std::fabs(dot(ni, (1.0 / c.len) * (c.p1 - c.p0))) <= 1e-9);
            CHECK(dot(ni, xj - xi) > 0.0);
            CHECK(length(ni - nj) <= 1e-15);
            // Springs: Kn Lb = lambda kn, Ks Lb = lambda ks, Ktheta = kn Lb^2 / 12.
            CHECK(d.kn[q] == doctest::Approx(spec.lambda * mat.kn).epsilon(1e-15));
            CHECK(d.ks[q] == doctest::Approx(spec.lambda * mat.ks).epsilon(1e-15));
            CHECK(d.kr[q] == doctest::Approx(d.kn[q] * c.len * c.len / 12.0).epsilon(1e-12));
            CHECK(d.theta0[q] == 0.0);
            CHECK(d.base[q] == 0);
            CHECK(d.strength[q] == 1);
            CHECK(d.mode[q] == 0);
          }
        CHECK(static_cast<int>(w.bonds.size()) == expected);
        total_bonds += expected;
        // All sub-particles belong to base particle 0.
        for (std::size_t i = 0; i < parts.size(); ++i) CHECK(w.bodies.base[i] == 0);
      }
  // The sample exercised both sides of the threshold.
  CHECK(polygons == 2 * 7 * 6);
  CHECK(total_bonds > 200);
  CHECK(total_skipped > 0);
}

TEST_CASE("add_base_particle validates before changing the world") {
  World w;
  const auto m = add_material(w, Material{});
  add_bond_strength(w, BondStrength{});
  Rng rng{3, 0};
  const Poly base = random_angular_polygon(rng, 6, 6, 0.1);
  Parts parts = split_voronoi(base, 3, rng);
  BondSpec bad;
  bad.strength = 5;  // no such strength
  CHECK_THROWS_AS(add_base_particle(w, parts, m, bad), std::invalid_argument);
  parts[1] = {parts[1][0], parts[1][0], parts[1][1]};  // degenerate part
  CHECK_THROWS_AS(add_base_particle(w, parts, m, BondSpec{}), std::invalid_argument);
  CHECK(w.bodies.size() == 0);
  CHECK(w.bonds.size() == 0);
}
