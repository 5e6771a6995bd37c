// Polygon validation and mass properties against closed forms, the
// deterministic elementary functions against libm, and the polygon generator.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "geom/generate.hpp"
#include "geom/polygon.hpp"
#include "geom/rng.hpp"
#include "geom/trig.hpp"

using namespace breccia;

namespace {

constexpr double kPi = std::numbers::pi;

std::vector<Vec2> rectangle(double w, double h, Vec2 o = {}) {
  return {o, o + Vec2{w, 0.0}, o + Vec2{w, h}, o + Vec2{0.0, h}};
}

std::vector<Vec2> regular(int n, double r, Vec2 o = {}, double phase = 0.0) {
  std::vector<Vec2> v;
  for (int k = 0; k < n; ++k) {
    const double a = phase + 2.0 * kPi * k / n;
    v.push_back(o + r * Vec2{std::cos(a), std::sin(a)});
  }
  return v;
}

// Relative closeness with an absolute floor, for quantities of scale `ref`.
bool near(double a, double b, double rel, double ref) { return std::fabs(a - b) <= rel * ref; }

bool has(const std::string& msg, const char* word) { return msg.find(word) != std::string::npos; }

}  // namespace

// Shoelace formulas are exact up to rounding: a few ulp of the largest term
// (coordinates^2 or ^4), hence relative 1e-13 for unit-scale shapes.
TEST_CASE("mass properties of rectangles and squares") {
  for (const double w : {1.0, 2.5, 1e-3, 40.0})
    for (const double h : {1.0, 0.3, 7.0}) {
      const Vec2 o{3.0 * w, -2.0 * h};
      const MassProps m = mass_properties(rectangle(w, h, o));
      const double a = w * h;
      CHECK(near(m.area, a, 1e-13, a));
      CHECK(near(m.centroid.x, o.x + 0.5 * w, 1e-13, w + std::fabs(o.x)));
      CHECK(near(m.centroid.y, o.y + 0.5 * h, 1e-13, h + std::fabs(o.y)));
      const double j = a * (w * w + h * h) / 12.0;
      CHECK(near(m.polar_moment, j, 1e-12, j));
      CHECK(near(signed_area(rectangle(w, h, o)), a, 1e-12, a));
    }
}

TEST_CASE("mass properties of regular polygons") {
  // Polar moment about the centre: n triangles (O, P, Q) with |P| = |Q| = R
  // and angle alpha = 2 pi/n, each J_O = A_t (|P|^2 + |Q|^2 + P.Q)/6, so
  // J = n R^4 sin(alpha) (2 + cos(alpha)) / 12.
  for (int n = 3; n <= 16; ++n) {
    const double r = 0.7, alpha = 2.0 * kPi / n;
    const Vec2 o{-1.5, 2.25};
    const MassProps m = mass_properties(regular(n, r, o, 0.1 * n));
    const double a = 0.5 * n * r * r * std::sin(alpha);
    const double j = n * std::pow(r, 4) * std::sin(alpha) * (2.0 + std::cos(alpha)) / 12.0;
    CHECK(near(m.area, a, 1e-13, a));
    CHECK(length(m.centroid - o) <= 1e-13 * (r + length(o)));
    CHECK(near(m.polar_moment, j, 1e-12, j));
    CHECK(equivalent_diameter(m.area) == doctest::Approx(2.0 * std::sqrt(a / kPi)).epsilon(1e-14));
    CHECK(bounding_radius(regular(n, r, o), o) == doctest::Approx(r).epsilon(1e-14));
  }
}

TEST_CASE("mass properties of right triangles") {
  // Legs a, b at the origin: A = ab/2, centroid (a/3, b/3), J = A (a^2 + b^2)/18.
  for (const double a : {1.0, 3.0, 0.01})
    for (const double b : {1.0, 0.5, 20.0}) {
      const std::vector<Vec2> t{{0.0, 0.0}, {a, 0.0}, {0.0, b}};
      const MassProps m = mass_properties(t);
      const double area = 0.5 * a * b, j = area * (a * a + b * b) / 18.0;
      CHECK(near(m.area, area, 1e-14, area));
      CHECK(near(m.centroid.x, a / 3.0, 1e-14, a));
      CHECK(near(m.centroid.y, b / 3.0, 1e-14, b));
      CHECK(near(m.polar_moment, j, 1e-12, j));
    }
}

TEST_CASE("mass properties are invariant under translation and rotation") {
  Rng rng{11, 0};
  for (int t = 0; t < 200; ++t) {
    const double d = rng.uniform(1e-3, 2.0);
    const std::vector<Vec2> p = random_angular_polygon(rng, 3, 16, d);
    const MassProps m0 = mass_properties(p);
    // Far from the origin the shift to the first vertex keeps accuracy: the
    // error is a few ulp of the offset (1e3 d) times the size, so 1e-10.
    const Vec2 shift{rng.uniform(-1e3, 1e3) * d, rng.uniform(-1e3, 1e3) * d};
    const double ang = rng.uniform(0.0, 2.0 * kPi);
    const Rot q{std::cos(ang), std::sin(ang)};
    std::vector<Vec2> moved;
    for (const Vec2 v : p) moved.push_back(rotate(q, v) + shift);
    const MassProps m1 = mass_properties(moved);
    CHECK(near(m1.area, m0.area, 1e-10, m0.area));
    CHECK(near(m1.polar_moment, m0.polar_moment, 1e-9, m0.polar_moment));
    CHECK(length(m1.centroid - (rotate(q, m0.centroid) + shift)) <= 1e-12 * length(shift) + 1e-14 * d);
    CHECK(validate_polygon(moved).empty());
  }
}

TEST_CASE("validate_polygon names each failure") {
  const std::vector<Vec2> sq = rectangle(1.0, 1.0);
  CHECK(validate_polygon(sq).empty());
  CHECK(validate_polygon(regular(16, 1.0)).empty());

  const std::vector<Vec2> two{{0, 0}, {1, 0}};
  CHECK(has(validate_polygon(two), "vertices; allowed 3 to 16"));
  CHECK(has(validate_polygon(std::vector<Vec2>{}), "has 0 vertices"));
  CHECK(has(validate_polygon(regular(17, 1.0)), "has 17 vertices"));

  const std::vector<Vec2> cw{sq[0], sq[3], sq[2], sq[1]};
  CHECK(has(validate_polygon(cw), "clockwise; vertices must run counter-clockwise"));

  // A dart: vertex 2 is reflex.
  const std::vector<Vec2> dart{{0, 0}, {2, 0}, {1, 0.5}, {1, 2}};
  const std::string dmsg = validate_polygon(dart);
  CHECK(has(dmsg, "not convex"));
  CHECK(has(dmsg, "vertex 2"));

  const std::vector<Vec2> repeated{{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 1}};
  CHECK(has(validate_polygon(repeated), "repeat"));

  const std::vector<Vec2> collinear{{0, 0}, {0.5, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::string cmsg = validate_polygon(collinear);
  CHECK(has(cmsg, "collinear"));
  CHECK(has(cmsg, "vertex 1"));

  std::vector<Vec2> nan = sq;
  nan[2].y = std::nan("");
  CHECK(has(validate_polygon(nan), "vertex 2 is not finite"));
  std::vector<Vec2> inf = sq;
  inf[1].x = INFINITY;
  CHECK(has(validate_polygon(inf), "not finite"));

  const std::vector<Vec2> point{{1, 1}, {1, 1}, {1, 1}};
  CHECK(has(validate_polygon(point), "zero extent"));

  // A pentagram turns left at every vertex yet winds twice.
  std::vector<Vec2> star;
  for (int k = 0; k < 5; ++k) star.push_back(regular(5, 1.0)[static_cast<std::size_t>((2 * k) % 5)]);
  CHECK(has(validate_polygon(star), "winds more than once"));
}

// ---- deterministic elementary functions ------------------------------------
// Reference: the long-double libm (64-bit significand, ~1e-19 relative), so
// the check measures our own error, not libm's double rounding; the brief's
// bound 4e-16 |x| + 1e-16 allows about 1 ulp of a unit result, and grows with
// |x| to cover the fmod by the double 2 pi used for |x| >= 2^19.
TEST_CASE("det_sin and det_cos match libm") {
  Rng rng{5, 0};
  double worst = 0.0;
  for (int i = 0; i < 400000; ++i) {
    double x = 0.0;
    switch (i % 5) {
      case 0: x = rng.uniform(-1.0, 1.0); break;
      case 1: x = rng.uniform(-10.0, 10.0); break;
      case 2: x = rng.uniform(-1e4, 1e4); break;
      case 3: x = rng.uniform(-1e7, 1e7); break;
      default: x = std::ldexp(rng.uniform(-1.0, 1.0), -static_cast<int>(rng.below(60))); break;
    }
    const long double tol = 4e-16L * std::fabs(x) + 1e-16L;
    const long double es = std::fabs(det_sin(x) - std::sin(static_cast<long double>(x)));
    const long double ec = std::fabs(det_cos(x) - std::cos(static_cast<long double>(x)));
    worst = std::fmax(worst, static_cast<double>(std::fmax(es, ec) / tol));
    if (es > tol || ec > tol) {
      INFO("x = " << x << " sin err " << static_cast<double>(es) << " cos err " << static_cast<double>(ec));
      CHECK(false);
    }
  }
  MESSAGE("worst sin/cos error / tolerance: " << worst);
  // Multiples of pi/2 and exact small values.
  CHECK(det_sin(0.0) == 0.0);
  CHECK(std::signbit(det_sin(-0.0)));
  CHECK(det_cos(0.0) == 1.0);
  // Near a multiple of pi/2 the result is tiny; the three-piece pi/2 keeps it
  // to 1e-14 relative.
  CHECK(std::fabs(det_cos(kPi / 2) - std::cos(kPi / 2)) < 1e-14 * std::cos(kPi / 2));
  CHECK(std::fabs(det_sin(kPi) - std::sin(kPi)) < 1e-14 * std::sin(kPi));
  CHECK(std::fabs(det_sin(1e6 * kPi) - std::sin(1e6 * kPi)) < 1e-9);
  CHECK(std::isnan(det_sin(INFINITY)));
  CHECK(std::isnan(det_cos(std::nan(""))));
}

TEST_CASE("det_atan2 matches libm") {
  Rng rng{6, 0};
  for (int i = 0; i < 400000; ++i) {
    const double y = rng.uniform(-1.0, 1.0) * std::ldexp(1.0, static_cast<int>(rng.below(60)) - 30);
    const double x = rng.uniform(-1.0, 1.0) * std::ldexp(1.0, static_cast<int>(rng.below(60)) - 30);
    const long double ref = std::atan2(static_cast<long double>(y), static_cast<long double>(x));
    const long double tol = 4e-16L * std::fabs(ref) + 1e-16L;
    if (std::fabs(det_atan2(y, x) - ref) > tol) {
      INFO("atan2(" << y << ", " << x << ")");
      CHECK(false);
    }
  }
  // C library conventions for zeros, axes and infinities.
  const double specials[] = {0.0, -0.0, 1.0, -1.0, 3.5, -2.0, INFINITY, -INFINITY};
  for (const double y : specials)
    for (const double x : specials) {
      INFO("atan2(" << y << ", " << x << ")");
      CHECK(std::fabs(det_atan2(y, x) - std::atan2(y, x)) <= 4.5e-16);
      CHECK(std::signbit(det_atan2(y, x)) == std::signbit(std::atan2(y, x)));
    }
  CHECK(std::isnan(det_atan2(std::nan(""), 1.0)));
}

TEST_CASE("det_exp and det_log match libm") {
  Rng rng{8, 0};
  for (int i = 0; i < 200000; ++i) {
    const double x = rng.uniform(-700.0, 700.0);
    const long double e = std::exp(static_cast<long double>(x));
    CHECK(std::fabs(det_exp(x) - e) <= 2.3e-16L * e);  // 1 ulp relative
    const double y = std::ldexp(rng.uniform(0.5, 1.0), static_cast<int>(rng.below(400)) - 200);
    const long double l = std::log(static_cast<long double>(y));
    CHECK(std::fabs(det_log(y) - l) <= 2.3e-16L * std::fabs(l) + 1e-300L);
  }
  CHECK(det_exp(0.0) == 1.0);
  CHECK(det_log(1.0) == 0.0);
  CHECK(det_exp(1000.0) == INFINITY);
  CHECK(det_exp(-1000.0) == 0.0);
  CHECK(std::isnan(det_log(-1.0)));
}

// ---- generator --------------------------------------------------------------
TEST_CASE("random_angular_polygon: valid, angular, sized and centred") {
  Rng rng{2024, 0};
  int count[kMaxVertices + 1] = {};
  for (int t = 0; t < 3000; ++t) {
    const int lo = t < 2000 ? 5 : 3, hi = t < 2000 ? 8 : 16;
    const double d = rng.uniform(0.5e-3, 3e-3);
    const std::vector<Vec2> p = random_angular_polygon(rng, lo, hi, d);
    const int n = static_cast<int>(p.size());
    REQUIRE(n >= lo);
    REQUIRE(n <= hi);
    if (t < 2000) ++count[n];
    CHECK(validate_polygon(p).empty());
    const MassProps m = mass_properties(p);
    // Scaling by sqrt(target/area) is exact up to a few ulp.
    CHECK(near(equivalent_diameter(m.area), d, 1e-14, d));
    CHECK(length(m.centroid) <= 1e-15 * d);
    const double min_edge = n <= 10 ? 0.15 * d : 0.0;
    double turn_max = 0.0;
    for (int k = 0; k < n; ++k) {
      const Vec2 a = p[static_cast<std::size_t>(k)], b = p[static_cast<std::size_t>((k + 1) % n)],
                 c = p[static_cast<std::size_t>((k + 2) % n)];
      CHECK(length(b - a) >= min_edge);
      CHECK(cross(b - a, c - b) > 0.0);  // every interior angle below 180 deg
      turn_max = std::fmax(turn_max, std::atan2(cross(b - a, c - b), dot(b - a, c - b)));
    }
    // Angular: the sharpest corner turns more than a regular n-gon's.
    CHECK(turn_max > 2.0 * kPi / n);
  }
  // n uniform in [5, 8]: 500 expected each, sd ~19; 6 sd is a safe band.
  for (int n = 5; n <= 8; ++n) {
    CHECK(count[n] > 500 - 115);
    CHECK(count[n] < 500 + 115);
  }
}

namespace {
// FNV-1a over the bits of every coordinate: a witness of bit-identical output.
std::uint64_t hash_polys(const std::vector<std::vector<Vec2>>& ps) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& p : ps)
    for (const Vec2 v : p)
      for (const double c : {v.x, v.y}) {
        std::uint64_t b;
        std::memcpy(&b, &c, sizeof b);
        for (int k = 0; k < 8; ++k) {
          h ^= (b >> (8 * k)) & 0xFF;
          h *= 1099511628211ull;
        }
      }
  return h;
}
}  // namespace

TEST_CASE("random_angular_polygon rejects bad arguments") {
  Rng rng{1, 0};
  CHECK_THROWS_AS(random_angular_polygon(rng, 2, 8, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(random_angular_polygon(rng, 5, 17, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(random_angular_polygon(rng, 8, 5, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(random_angular_polygon(rng, 5, 8, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(random_angular_polygon(rng, 5, 8, std::nan("")), std::invalid_argument);
  CHECK_THROWS_AS(sample_diameter(rng, Gradation{2.0, 1.0, false}), std::invalid_argument);
  CHECK_THROWS_AS(sample_diameter(rng, Gradation{0.0, 1.0, true}), std::invalid_argument);
}

TEST_CASE("random_angular_polygon is deterministic") {
  auto make = [](std::uint64_t seed) {
    Rng rng{seed, 0};
    std::vector<std::vector<Vec2>> ps;
    for (int t = 0; t < 100; ++t) ps.push_back(random_angular_polygon(rng, 5, 8, 1e-3 * (1 + t % 3)));
    return ps;
  };
  const auto a = make(77), b = make(77), c = make(78);
  CHECK(hash_polys(a) == hash_polys(b));
  CHECK(hash_polys(a) != hash_polys(c));
  // Golden value: the same bits with g++ 12 and clang++ 14 (Debian 12) at
  // -O0, -O2 and -O3 -march=native; a change means generated assemblies changed.
  CHECK(hash_polys(a) == 0x45b65ca118581c56ull);
}

TEST_CASE("sample_diameter") {
  Rng rng{3, 0};
  const Gradation uni{1e-3, 3e-3, false}, logu{1e-3, 1e-1, true};
  int below_mid_u = 0, below_mid_l = 0;
  for (int i = 0; i < 20000; ++i) {
    const double du = sample_diameter(rng, uni), dl = sample_diameter(rng, logu);
    CHECK(du >= uni.d_min);
    CHECK(du <= uni.d_max);
    CHECK(dl >= logu.d_min);
    CHECK(dl <= logu.d_max);
    below_mid_u += du < 2e-3;
    below_mid_l += dl < 1e-2;  // the geometric mean: the log-uniform median
  }
  // Binomial(20000, 1/2): sd 71; 6 sd band.
  CHECK(std::abs(below_mid_u - 10000) < 430);
  CHECK(std::abs(below_mid_l - 10000) < 430);
  const Gradation one{2e-3, 2e-3, true};
  CHECK(sample_diameter(rng, one) == 2e-3);
}
