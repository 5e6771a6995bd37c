// The wall stage's list of the slots that may touch (step/wall_near.hpp):
// every step it must hold each (wall, body) whose bounding circle reaches
// past the wall, in slot order, while bodies and walls move, and it must
// last (be rebuilt rarely) while they move little; a wall that turns
// rebuilds it.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "geom/generate.hpp"
#include "geom/rng.hpp"
#include "step/build.hpp"
#include "step/wall_near.hpp"
#include "step/world.hpp"

using namespace breccia;

namespace {

// 400 polygons of bounding radius ~0.5 on a jittered grid in [0, 20]^2,
// inside four walls touching the outer rows.
World boxed_world() {
  World w;
  const auto mat = add_material(w, Material{});
  Rng rng{5, 0};
  for (int k = 0; k < 400; ++k) {
    auto p = random_angular_polygon(rng, 5, 8, 1.0);
    const Vec2 c{1.0 * (k % 20) + 0.5 + rng.uniform(-0.1, 0.1), 1.0 * (k / 20) + 0.5 + rng.uniform(-0.1, 0.1)};
    for (Vec2& v : p) v = v + c;
    add_polygon_body(w, p, mat);
  }
  add_box_walls(w, 0.05, 0.05, 19.95, 19.95, mat);
  return w;
}

// Every slot whose bounding circle reaches past its wall is in the list, and
// the list ascends.
void check_superset(std::span<const std::int64_t> list, const World& w) {
  const Bodies& b = w.bodies;
  const auto n = static_cast<std::int64_t>(b.size());
  CHECK(std::is_sorted(list.begin(), list.end()));
  std::int64_t missing = 0, touching = 0;
  for (std::size_t q = 0; q < w.walls.size(); ++q)
    for (std::int64_t i = 0; i < n; ++i) {
      const Wall& wl = w.walls[q];
      if ((wl.normal.x * b.x[i] + wl.normal.y * b.y[i]) - wl.offset >= b.radius[i]) continue;
      ++touching;
      const std::int64_t slot = static_cast<std::int64_t>(q) * n + i;
      missing += !std::binary_search(list.begin(), list.end(), slot);
    }
  CHECK(missing == 0);
  CHECK(touching > 0);  // (the check has something to find)
}

}  // namespace

TEST_CASE("wall near list: a superset every step while bodies and walls move, rebuilt rarely") {
  World w = boxed_world();
  Bodies& b = w.bodies;
  const std::vector<double> rx = b.x, ry = b.y;  // the "broad phase" reference
  const double skin = 0.1, reach = 4.0 * skin;
  Rng rng{9, 0};
  WallNear wn;
  for (int step = 0; step < 600; ++step) {
    // Random walks of 2e-3 per step (a body wanders ~0.05 in 600 steps, some
    // further), walls closing in by 2e-3 per step (1.2 in all: past the
    // outer row, into the second, so a list that is not rebuilt in time
    // misses slots).
    double disp = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i) {
      b.x[i] += rng.uniform(-2e-3, 2e-3);
      b.y[i] += rng.uniform(-2e-3, 2e-3);
      disp = std::max(disp, std::hypot(b.x[i] - rx[i], b.y[i] - ry[i]));
    }
    for (Wall& wl : w.walls) wl.offset += 2e-3;
    check_superset(near_wall_slots(wn, b, w.walls, disp, step == 0, reach), w);
  }
  // The walls travel 1.2 and the list lasts until they (with the bodies)
  // use up 3/4 of its reach: 0.3 at most, so 5 builds at the least, and
  // ~0.2 of travel each, so not many more.
  MESSAGE("builds " << wn.builds);
  CHECK(wn.builds >= 5);
  CHECK(wn.builds <= 10);
  // Fewer slots than a full pass would measure (4 walls x 400 bodies).
  CHECK(wn.slots.size() < 400);
}

TEST_CASE("wall near list: rebuilt when a wall turns, when asked to, or when the bodies change") {
  World w = boxed_world();
  WallNear wn;
  near_wall_slots(wn, w.bodies, w.walls, 0.0, true, 0.4);
  CHECK(wn.builds == 1);
  near_wall_slots(wn, w.bodies, w.walls, 0.0, false, 0.4);
  CHECK(wn.builds == 1);  // nothing moved: the same list
  near_wall_slots(wn, w.bodies, w.walls, 0.0, true, 0.4);
  CHECK(wn.builds == 2);  // a new broad-phase reference
  const double c = std::cos(0.01), s = std::sin(0.01);
  const Vec2 n0 = w.walls[0].normal;
  w.walls[0].normal = {c * n0.x - s * n0.y, s * n0.x + c * n0.y};
  check_superset(near_wall_slots(wn, w.bodies, w.walls, 0.0, false, 0.4), w);
  CHECK(wn.builds == 3);  // the wall turned
  add_polygon_body(w, std::vector<Vec2>{{1, 0.1}, {1.5, 0.1}, {1.2, 0.5}}, 0);
  check_superset(near_wall_slots(wn, w.bodies, w.walls, 0.0, false, 0.4), w);
  CHECK(wn.builds == 4);  // a body was added
  CHECK(std::binary_search(wn.slots.begin(), wn.slots.end(), static_cast<std::int64_t>(400)));  // it is near wall 0
}
