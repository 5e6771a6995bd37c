// Splitting base polygons into tiling sub-polygons, and their shared edges,
// checked against independent computations.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "geom/clip.hpp"
#include "geom/generate.hpp"
#include "geom/polygon.hpp"
#include "geom/rng.hpp"
#include "geom/split.hpp"

using namespace breccia;

namespace {

using Poly = std::vector<Vec2>;
using Parts = std::vector<Poly>;
using Splitter = Parts (*)(std::span<const Vec2>, int, Rng&);

double perimeter(const Poly& p) {
  double s = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) s += length(p[(k + 1) % p.size()] - p[k]);
  return s;
}

double boundary_distance(const Poly& poly, Vec2 p) {
  double d = INFINITY;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vec2 a = poly[k], e = poly[(k + 1) % poly.size()] - a;
    double t = dot(p - a, e) / dot(e, e);
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    d = std::fmin(d, length(p - (a + t * e)));
  }
  return d;
}

// The convex polygon grown outwards by eps: each edge's line moved by eps
// along its outward normal, vertices at the crossings of neighbouring lines.
Poly grow(const Poly& p, double eps) {
  const std::size_t n = p.size();
  std::vector<Vec2> nrm(n);
  std::vector<double> off(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 e = p[(k + 1) % n] - p[k];
    nrm[k] = (1.0 / length(e)) * Vec2{e.y, -e.x};
    off[k] = dot(nrm[k], p[k]) + eps;
  }
  Poly g(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t j = (k + n - 1) % n;  // lines j and k meet at vertex k
    const double det = cross(nrm[j], nrm[k]);
    g[k] = (1.0 / det) * Vec2{off[j] * nrm[k].y - off[k] * nrm[j].y, nrm[j].x * off[k] - nrm[k].x * off[j]};
  }
  return g;
}

std::uint64_t hash_parts(const Parts& ps) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& p : ps) {
    h = (h ^ p.size()) * 1099511628211ull;
    for (const Vec2 v : p)
      for (const double c : {v.x, v.y}) {
        std::uint64_t b;
        std::memcpy(&b, &c, sizeof b);
        for (int k = 0; k < 8; ++k) h = (h ^ ((b >> (8 * k)) & 0xFF)) * 1099511628211ull;
      }
  }
  return h;
}

}  // namespace

TEST_CASE("split_voronoi and split_chords tile random polygons") {
  const Splitter methods[2] = {split_voronoi, split_chords};
  const std::string names[2] = {"voronoi", "chords"};
  Rng rng{9001, 0};
  for (int m = 0; m < 2; ++m) {
    int total = 0, reached = 0, adjacent = 0;
    for (int t = 0; t < 1400; ++t) {
      const int k = 2 + t % 7;
      const double d = rng.uniform(1e-3, 5e-3);
      const Poly base = random_angular_polygon(rng, t % 2 ? 5 : 3, t % 2 ? 8 : 16, d);
      const Parts parts = methods[m](base, k, rng);
      INFO(names[m] << " polygon " << t << " k = " << k);
      ++total;
      reached += static_cast<int>(parts.size()) == k;
      REQUIRE(!parts.empty());
      CHECK(static_cast<int>(parts.size()) <= k);
      CHECK(check_tiling(base, parts) == "");
      const double base_area = signed_area(base);
      for (const Poly& p : parts) {
        CHECK(validate_polygon(p) == "");
        CHECK(signed_area(p) >= kSplitMinAreaFraction * base_area);
        for (std::size_t i = 0; i < p.size(); ++i) CHECK(length(p[(i + 1) % p.size()] - p[i]) >= kSplitMinEdge * d);
        CHECK(4.0 * std::numbers::pi * signed_area(p) >= kSplitMinRoundness * perimeter(p) * perimeter(p) * (1 - 1e-12));
      }

      // Shared edges against the grown-overlap estimate: A grown by eps
      // overlaps B by eps L + O(eps^2 / tan(corner angle)) where they share a
      // length L, and by O(eps^2 / tan) where they only touch at a point. With
      // eps = 1e-8 d the estimate area/eps is within ~1e-6 d of L unless a
      // corner angle is below 0.01 rad, which the split's edge limits exclude.
      const double min_length = 0.02 * d, eps = 1e-8 * d, slack = 1e-6 * d;
      const std::vector<SharedEdge> se = shared_edges(parts, min_length);
      std::size_t next = 0;
      for (std::size_t a = 0; a < parts.size(); ++a)
        for (std::size_t b = a + 1; b < parts.size(); ++b) {
          const Poly ga = grow(parts[a], eps);
          Overlap o;
          const double est = overlap_convex(ga.data(), static_cast<int>(ga.size()), parts[b].data(),
                                            static_cast<int>(parts[b].size()), o)
                                 ? o.area / eps
                                 : 0.0;
          const bool listed = next < se.size() && se[next].a == static_cast<int>(a) && se[next].b == static_cast<int>(b);
          INFO("pair " << a << "," << b << " estimated shared length / d " << est / d);
          if (listed) {
            const SharedEdge& e = se[next++];
            ++adjacent;
            CHECK(std::fabs(length(e.p1 - e.p0) - est) <= slack);
            for (const Vec2 q : {e.p0, e.p1}) {
              CHECK(boundary_distance(parts[a], q) <= 1e-9 * d);
              CHECK(boundary_distance(parts[b], q) <= 1e-9 * d);
            }
            // p0 -> p1 runs along a counter-clockwise: b lies on its right.
            const Vec2 cb = mass_properties(parts[b]).centroid;
            CHECK(cross(e.p1 - e.p0, cb - e.p0) < 0.0);
          } else {
            CHECK(est <= min_length + slack);
          }
        }
      CHECK(next == se.size());  // every entry matched, in (a, b) order

      // Global count: the parts' perimeters are the base's plus twice every
      // interior boundary, and each interior boundary between two convex
      // parts is one segment, so with min_length 0 the shared edges must
      // account for all of it (to rounding, 1e-9 d).
      double sum = 0.0, shared = 0.0;
      for (const Poly& p : parts) sum += perimeter(p);
      for (const SharedEdge& e : shared_edges(parts, 0.0)) shared += length(e.p1 - e.p0);
      CHECK(std::fabs(sum - perimeter(base) - 2.0 * shared) <= 1e-9 * d);
    }
    MESSAGE(names[m] << ": " << reached << " of " << total << " splits reached k; " << adjacent << " bonds");
    CHECK(reached >= total * 95 / 100);
  }
}

TEST_CASE("splitting is deterministic") {
  auto run = [](Splitter f, std::uint64_t seed) {
    Rng rng{seed, 0};
    Parts all;
    for (int t = 0; t < 40; ++t) {
      const Poly base = random_angular_polygon(rng, 5, 8, 2e-3);
      for (Poly& p : f(base, 2 + t % 7, rng)) all.push_back(std::move(p));
    }
    return std::pair{hash_parts(all), rng.counter};
  };
  for (const Splitter f : {split_voronoi, split_chords}) {
    const auto a = run(f, 5), b = run(f, 5), c = run(f, 6);
    CHECK(a == b);
    CHECK(a.first != c.first);
  }
  // Golden values: the same bits with g++ 12 and clang++ 14 at -O0, -O2 and
  // -O3 -march=native; a change means split assemblies changed.
  CHECK(run(split_voronoi, 5).first == 0x165a9f836a62ac3full);
  CHECK(run(split_chords, 5).first == 0x3a16753e1377839eull);
}

TEST_CASE("splitting: edge cases") {
  Rng rng{77, 0};
  const Poly base = random_angular_polygon(rng, 6, 6, 1.0);
  for (const Splitter f : {split_voronoi, split_chords}) {
    for (const int k : {-3, 0, 1}) {
      const Parts p = f(base, k, rng);
      REQUIRE(p.size() == 1);
      CHECK(p[0] == base);
    }
    // 40 pieces, more than fit at 5 % of the area each: above 10 pieces the
    // floor is half the mean piece, so all 40 come (they used to stop at ~14).
    const Parts many = f(base, 40, rng);
    CHECK(many.size() == 40);
    CHECK(check_tiling(base, many) == "");
    // Above kSplitMaxPieces: treated as 64, valid pieces.
    const Parts most = f(base, 100, rng);
    CHECK(most.size() <= static_cast<std::size_t>(kSplitMaxPieces));
    CHECK(most.size() >= 2);
    CHECK(check_tiling(base, most) == "");
    const Poly cw(base.rbegin(), base.rend());
    CHECK_THROWS_AS(f(cw, 3, rng), std::invalid_argument);
  }
  // A square split in two by hand: one shared edge, found in both orders.
  const Poly sq{{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  const Parts halves{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{1, 0}, {2, 0}, {2, 1}, {1, 1}}};
  CHECK(check_tiling(sq, halves) == "");
  const std::vector<SharedEdge> se = shared_edges(halves, 0.1);
  REQUIRE(se.size() == 1);
  CHECK(se[0].a == 0);
  CHECK(se[0].b == 1);
  CHECK(se[0].p0 == Vec2{1, 0});
  CHECK(se[0].p1 == Vec2{1, 1});
  CHECK(shared_edges(halves, 1.0).empty());  // length 1 is not > 1
  // A T-junction: the right half cut again; the left half shares a part of
  // its edge with each quarter.
  const Parts three{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{1, 0}, {2, 0}, {2, 0.25}, {1, 0.25}},
                    {{1, 0.25}, {2, 0.25}, {2, 1}, {1, 1}}};
  CHECK(check_tiling(sq, three) == "");
  const std::vector<SharedEdge> st = shared_edges(three, 0.0);
  REQUIRE(st.size() == 3);
  CHECK(length(st[0].p1 - st[0].p0) == doctest::Approx(0.25));
  CHECK(length(st[1].p1 - st[1].p0) == doctest::Approx(0.75));
  CHECK(length(st[2].p1 - st[2].p0) == doctest::Approx(1.0));
  // check_tiling names failures.
  CHECK(check_tiling(sq, {halves[0]}).find("sum") != std::string::npos);
  CHECK(check_tiling(sq, {halves[0], halves[1], halves[1]}).find("sum") != std::string::npos);
  const Parts overlapping{{{0, 0}, {1.5, 0}, {1.5, 1}, {0, 1}}, {{0.5, 0}, {2, 0}, {2, 1}, {0.5, 1}}};
  const Parts outside{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{1, 0}, {2, 0}, {2.5, 1}, {1, 1}}};
  CHECK(check_tiling(sq, outside).find("outside") != std::string::npos);
  CHECK(check_tiling(sq, overlapping) != "");
  const Parts bad{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{1, 0}, {2, 1}, {2, 0}, {1, 1}}};
  CHECK(check_tiling(sq, bad).find("part 1") != std::string::npos);
}
