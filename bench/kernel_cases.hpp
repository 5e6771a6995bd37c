// Batches of candidate pairs for the narrow-phase benchmarks: bodies set up
// directly in the arrays the kernel reads, pairs (2k, 2k+1).
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "collide/narrow_kernel.hpp"
#include "collide/narrowphase.hpp"
#include "geom/generate.hpp"
#include "geom/polygon.hpp"
#include "geom/rng.hpp"
#include "geom/trig.hpp"
#include "../tests/scene.hpp"  // the fixtures shared with the tests
#include "state/bodies.hpp"

namespace breccia::bench {

struct PairSet {
  Bodies bodies;
  std::vector<std::int32_t> i, j;
  std::vector<std::int64_t> slot;
  KernelBodies view() const {
    KernelBodies k;
    k.x = bodies.x.data();
    k.y = bodies.y.data();
    k.radius = bodies.radius.data();
    k.world = reinterpret_cast<const double*>(bodies.world.data());
    k.vbegin = bodies.vbegin.data();
    k.vcount = bodies.vcount.data();
    return k;
  }
  KernelPairs pairs() const {
    KernelPairs p;
    p.i = i.data();
    p.j = j.data();
    p.slot = slot.data();
    p.count = i.size();
    return p;
  }
};

/// n pairs of angular polygons (min..max vertices, diameter ~1 m, +-10 %) in
/// a dense-packing mix: B's centre at a random direction from A's and at a
/// distance (0.72 .. 0.95) x (r_A + r_B), so the bounding circles overlap and
/// most pairs overlap by a few per cent of a diameter; about a quarter are
/// near misses, as among the candidates of the settled pile (74 % overlap).
inline PairSet polygon_pairs(int n, int min_v, int max_v, std::uint64_t seed = 5) {
  PairSet s;
  Rng rng{seed, 0};
  for (int k = 0; k < n; ++k) {
    // Pairs far apart, coordinates ~ 100 m.
    const auto p = test::random_pair(rng, min_v, max_v, 0.9, 1.1, 0.72, 0.95, {10.0 * (k % 64), 10.0 * (k / 64)});
    test::add_kernel_body(s.bodies, p.a);
    test::add_kernel_body(s.bodies, p.b);
    s.i.push_back(2 * k);
    s.j.push_back(2 * k + 1);
    s.slot.push_back(k);
  }
  return s;
}

/// Output arrays for n slots.
struct OutSet {
  NarrowOutput o;
  std::vector<std::int64_t> fallback;
  explicit OutSet(std::size_t n) {
    o.resize(n);
    fallback.resize(n);
  }
  KernelOut view(bool energy = false) {
    KernelOut k;
    k.hit = o.hit.data();
    k.area = o.area.data();
    k.px = o.px.data();
    k.py = o.py.data();
    k.nx = o.nx.data();
    k.ny = o.ny.data();
    k.depth = o.depth.data();
    k.energy = energy;
    k.fallback = fallback.data();
    return k;
  }
};

}  // namespace breccia::bench
