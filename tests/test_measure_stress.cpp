// Average stress, principal values and sin(phi_mob) against hand-derived cases.
// Tolerance: every expected value is an exact rational function of the inputs
// and the sums have at most a few hundred O(1)-relative terms, so round-off is
// a few hundred ulps at most: relative 1e-12 (absolute 1e-12 * scale for zeros).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "measure/stress.hpp"

using namespace breccia;

namespace {
constexpr double kTol = 1e-12;

Vec2 rot(Vec2 v, double a) { return {std::cos(a) * v.x - std::sin(a) * v.y, std::sin(a) * v.x + std::cos(a) * v.y}; }

/// Periodic n x n square lattice of disks of radius r (spacing 2r) carrying
/// sigma = diag(p1, p2): a cell of side 2r transmits p1 * 2r across its vertical
/// faces and p2 * 2r across its horizontal ones. Each disk owns its right and
/// upper contact. Rotated by `a` (positions and forces alike).
std::vector<ForceBranch> lattice(int n, double r, double p1, double p2, double a) {
  std::vector<ForceBranch> c;
  for (int i = 0; i < n * n; ++i) {
    c.push_back({rot({2 * r * p1, 0}, a), rot({2 * r, 0}, a)});
    c.push_back({rot({0, 2 * r * p2}, a), rot({0, 2 * r}, a)});
  }
  return c;
}

void check_tensor(const Tensor2& t, double xx, double xy, double yx, double yy, double scale) {
  CHECK(t.xx == doctest::Approx(xx).epsilon(kTol).scale(scale));
  CHECK(t.xy == doctest::Approx(xy).epsilon(kTol).scale(scale));
  CHECK(t.yx == doctest::Approx(yx).epsilon(kTol).scale(scale));
  CHECK(t.yy == doctest::Approx(yy).epsilon(kTol).scale(scale));
}
}  // namespace

TEST_CASE("square lattice under hydrostatic load gives p I") {
  const int n = 10;
  const double r = 0.01, p = 1.0e6;
  const auto c = lattice(n, r, p, p, 0.0);
  const double area = n * n * 4 * r * r;
  // Each disk: sum f.l = 2 contacts x (2 r p)(2 r) over its cell (2r)^2 -> p per axis.
  check_tensor(average_stress(c, area), p, 0, 0, p, p);
  // Rotated 45 degrees the load is still isotropic.
  check_tensor(average_stress(lattice(n, r, p, p, std::numbers::pi / 4), area), p, 0, 0, p, p);
}

TEST_CASE("rotated biaxial lattice: R diag(p1,p2) R^T and its principal axes") {
  const int n = 6;
  const double r = 0.5, p1 = 3.0e6, p2 = 1.0e6;
  const double area = n * n * 4 * r * r;
  for (double a : {std::numbers::pi / 4, 0.3, -1.2}) {
    CAPTURE(a);
    const Tensor2 s = average_stress(lattice(n, r, p1, p2, a), area);
    const double c = std::cos(a), sn = std::sin(a);
    const double off = (p1 - p2) * c * sn;
    check_tensor(s, p1 * c * c + p2 * sn * sn, off, off, p1 * sn * sn + p2 * c * c, p1);
    const Principal pr = principal(s);
    CHECK(pr.s1 == doctest::Approx(p1).epsilon(kTol));
    CHECK(pr.s3 == doctest::Approx(p2).epsilon(kTol));
    CHECK(pr.angle_rad == doctest::Approx(a).epsilon(kTol));
    CHECK(sin_phi_mobilised(pr.s1, pr.s3) == doctest::Approx(0.5).epsilon(kTol));
  }
}

TEST_CASE("finite lattice in a box: interior + wall contacts and boundary forces agree") {
  // n x n disks of radius r filling [0, 2rn]^2 under p: interior contacts carry
  // F = 2 r p over branch 2r; each wall contact carries F over the half branch r
  // (contact point - centroid, with the force on the wall). Per axis:
  // n(n-1) F 2r + 2n F r = 4 r^2 p n^2 = p A.
  const int n = 5;
  const double r = 0.02, p = 2.0e5, f = 2 * r * p, side = 2 * r * n;
  std::vector<ForceBranch> c;
  std::vector<Vec2> pts, wall_forces;  // forces of the walls on the disks
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 x{r + 2 * r * i, r + 2 * r * j};
      if (i + 1 < n) c.push_back({{f, 0}, {2 * r, 0}});
      if (j + 1 < n) c.push_back({{0, f}, {0, 2 * r}});
      // Walls: left, right, bottom, top. Force on the wall = minus the wall's push.
      auto wall = [&](Vec2 point, Vec2 push) {
        c.push_back({-push, point - x});
        pts.push_back(point);
        wall_forces.push_back(push);
      };
      if (i == 0) wall({0, x.y}, {f, 0});
      if (i == n - 1) wall({side, x.y}, {-f, 0});
      if (j == 0) wall({x.x, 0}, {0, f});
      if (j == n - 1) wall({x.x, side}, {0, -f});
    }
  check_tensor(average_stress(c, side * side), p, 0, 0, p, p);
  // Boundary form: wall forces balance (sum f = 0), so any origin gives p I.
  check_tensor(average_stress_boundary(pts, wall_forces, side * side, {side / 2, side / 2}), p, 0, 0, p, p);
  check_tensor(average_stress_boundary(pts, wall_forces, side * side), p, 0, 0, p, p);
}

TEST_CASE("boundary stress: square with corner forces, rectangle faces, shear sign") {
  // Square of side L under p: each side carries p L, half at each end corner, so
  // corner (+-L/2, +-L/2) gets (-+p L/2, -+p L/2). -(1/L^2) sum f_x x = 4 (p L^2/4) / L^2 = p.
  const double L = 0.4, p = 1.5e6;
  const std::vector<Vec2> pts{{L / 2, L / 2}, {-L / 2, L / 2}, {-L / 2, -L / 2}, {L / 2, -L / 2}};
  std::vector<Vec2> fs;
  for (Vec2 x : pts) fs.push_back({-p * L / 2 * (x.x > 0 ? 1 : -1), -p * L / 2 * (x.y > 0 ? 1 : -1)});
  check_tensor(average_stress_boundary(pts, fs, L * L), p, 0, 0, p, p);

  // Rectangle W x H, resultant p1 H on the vertical faces and p2 W on the
  // horizontal ones, at the face midpoints: diag(p1, p2).
  const double W = 2.0, H = 0.5, p1 = 4.0, p2 = 1.0;
  const std::vector<Vec2> mid{{W / 2, 0}, {-W / 2, 0}, {0, H / 2}, {0, -H / 2}};
  const std::vector<Vec2> fr{{-p1 * H, 0}, {p1 * H, 0}, {0, -p2 * W}, {0, p2 * W}};
  check_tensor(average_stress_boundary(mid, fr, W * H), p1, 0, 0, p2, p1);

  // Shear tractions that are +tau in the tension-positive convention
  // (t = sigma n: right face (0, tau H), top face (tau W, 0)) read -tau here.
  const double tau = 0.7;
  const std::vector<Vec2> fsh{{0, tau * H}, {0, -tau * H}, {tau * W, 0}, {-tau * W, 0}};
  check_tensor(average_stress_boundary(mid, fsh, W * H), 0, -tau, -tau, 0, tau);
}

TEST_CASE("index convention: first index force, second branch") {
  const std::vector<ForceBranch> c{{{1.0, 0.0}, {0.0, 1.0}}};
  check_tensor(average_stress(c, 1.0), 0, 1, 0, 0, 1);
  // The principal values use the symmetric part: xy = yx = 1/2 -> +-1/2 at 45 deg.
  const Principal pr = principal(average_stress(c, 1.0));
  CHECK(pr.s1 == doctest::Approx(0.5).epsilon(kTol));
  CHECK(pr.s3 == doctest::Approx(-0.5).epsilon(kTol));
  CHECK(pr.angle_rad == doctest::Approx(std::numbers::pi / 4).epsilon(kTol));
}

TEST_CASE("principal direction range and sin_phi_mobilised") {
  // xx < yy: major axis vertical, reported as +pi/2 (not -pi/2), also for xy = -0.
  CHECK(principal({1, 0, 0, 2}).angle_rad == doctest::Approx(std::numbers::pi / 2).epsilon(kTol));
  CHECK(principal({1, -0.0, -0.0, 2}).angle_rad == doctest::Approx(std::numbers::pi / 2).epsilon(kTol));
  CHECK(principal({2, 0, 0, 1}).angle_rad == 0.0);
  CHECK(principal({1, -1, -1, 1}).angle_rad == doctest::Approx(-std::numbers::pi / 4).epsilon(kTol));
  const Principal iso = principal({5, 0, 0, 5});
  CHECK(iso.s1 == 5.0);
  CHECK(iso.s3 == 5.0);
  CHECK(iso.angle_rad == 0.0);

  CHECK(sin_phi_mobilised(3.0, 1.0) == doctest::Approx(0.5).epsilon(kTol));
  CHECK(sin_phi_mobilised(1.0, 1.0) == 0.0);
  CHECK(sin_phi_mobilised(1.0, -1.0) == 0.0);  // s1 + s3 = 0
  CHECK(sin_phi_mobilised(-1.0, -3.0) == 0.0);  // tension: defined as 0
}

TEST_CASE("invalid input throws") {
  const std::vector<ForceBranch> c{{{1, 0}, {1, 0}}};
  CHECK_THROWS_AS(average_stress(c, 0.0), std::invalid_argument);
  const std::vector<Vec2> pts{{0, 0}}, fs{};
  CHECK_THROWS_AS(average_stress_boundary(pts, fs, 1.0), std::invalid_argument);
}
