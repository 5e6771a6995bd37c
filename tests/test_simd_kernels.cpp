// The narrow-phase kernels (lib/collide/narrow_kernel*.cpp) against the scalar
// reference (overlap_convex + contact_from_overlap through pair_geometry), bit
// for bit, for every SIMD level this CPU has: random, dense-packing and
// degenerate batches, full and partial (tails).
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "collide/narrow_kernel.hpp"
#include "collide/narrowphase.hpp"
#include "geom/clip.hpp"
#include "geom/generate.hpp"
#include "geom/polygon.hpp"
#include "geom/rng.hpp"
#include "geom/trig.hpp"
#include "scene.hpp"
#include "state/contacts.hpp"
#include "step/world.hpp"
#include "simd_levels.hpp"

using namespace breccia;

namespace {

using Poly = std::vector<Vec2>;

struct Set {
  Bodies b;
  std::vector<std::int32_t> i, j;
};

void add_pair(Set& s, const Poly& a, const Poly& bb) {
  const auto k = static_cast<std::int32_t>(s.b.x.size());
  test::add_kernel_body(s.b, a);
  test::add_kernel_body(s.b, bb);
  s.i.push_back(k);
  s.j.push_back(k + 1);
}

Poly shifted(Poly p, Vec2 d) {
  for (Vec2& v : p) v = v + d;
  return p;
}

Poly rotated(const Poly& p, double ang, Vec2 about) {
  const Rot q{det_cos(ang), det_sin(ang)};
  Poly out;
  for (const Vec2 v : p) out.push_back(about + rotate(q, v - about));
  return out;
}

Poly regular(int n, double r, Vec2 c, double phase = 0.0) {
  Poly p;
  for (int k = 0; k < n; ++k) {
    const double a = phase + 2.0 * trig_detail::kPiHi * k / n;
    p.push_back({c.x + r * det_cos(a), c.y + r * det_sin(a)});
  }
  return p;
}

Poly box(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

// n pairs of random polygons at distances spread over the bounding circles.
Set random_set(int n, std::uint64_t seed, int vmin, int vmax, double dmin, double dmax, Vec2 origin = {}) {
  Set s;
  Rng rng{seed, 0};
  for (int k = 0; k < n; ++k) {
    const Vec2 at = origin + Vec2{5.0 * (k % 40), 5.0 * (k / 40)};
    const auto p = test::random_pair(rng, vmin, vmax, 0.3, 1.5, dmin, dmax, at);
    add_pair(s, p.a, p.b);
  }
  return s;
}

// Degenerate pairs: containment, coincident and collinear edges, vertex on
// vertex, identical polygons, exact small-integer coordinates.
Set degenerate_set() {
  Set s;
  Rng rng{99, 0};
  for (int rep = 0; rep < 6; ++rep) {
    const Vec2 c{3.0 * rep, 0.0};
    const Poly a = shifted(random_angular_polygon(rng, 5, 8, 1.0), c);
    const Poly b = shifted(random_angular_polygon(rng, 3, 16, 1.0), c);
    // identical
    add_pair(s, a, a);
    add_pair(s, b, b);
    // contained, both ways
    Poly small;
    for (const Vec2 v : a) small.push_back(c + 0.2 * (v - c));
    add_pair(s, a, small);
    add_pair(s, small, a);
    // sharing an edge exactly (B = A mirrored across its edge 0): zero area
    {
      const Vec2 p = a[0], q = a[1], t = q - p;
      Poly m;
      for (const Vec2 v : a) {
        const double u = dot(v - p, t) / dot(t, t);
        const Vec2 f = p + u * t;
        m.push_back(f + (f - v));
      }
      Poly mr(m.rbegin(), m.rend());
      add_pair(s, a, mr);
      // and pushed a little into A
      const Vec2 nrm = Vec2{t.y, -t.x} * (-0.01 / length(t));
      add_pair(s, a, shifted(mr, nrm));
    }
    // vertex on vertex: B moved so that its vertex 0 lands exactly on A's vertex 2
    add_pair(s, a, shifted(b, a[2] - b[0]));
    add_pair(s, b, shifted(a, b[1] - a[3]));
    // B rotated about one of A's vertices
    add_pair(s, a, rotated(a, 0.3, a[1]));
    add_pair(s, a, rotated(a, 1e-9, a[1]));
  }
  // Axis-aligned boxes with exact coordinates: collinear edges, dc == 0 often.
  for (int k = 0; k < 4; ++k) {
    const double o = 10.0 * k;
    add_pair(s, box(o, 0, o + 2, 2), box(o + 1, 0, o + 3, 2));    // collinear top and bottom
    add_pair(s, box(o, 0, o + 2, 2), box(o + 2, 0, o + 4, 2));    // touching along an edge
    add_pair(s, box(o, 0, o + 2, 2), box(o + 2, 2, o + 4, 4));    // corner on corner
    add_pair(s, box(o, 0, o + 2, 2), box(o + 1, 1, o + 3, 3));    // corner inside
    add_pair(s, box(o, 0, o + 2, 2), box(o, 0, o + 2, 2));        // identical
    add_pair(s, box(o, 0, o + 4, 4), box(o + 1, 1, o + 3, 3));    // contained
    add_pair(s, box(o, 0, o + 2, 2), box(o + 0.5, -1, o + 1.5, 3));  // a band across
    add_pair(s, box(o + 0.5, -1, o + 1.5, 3), box(o, 0, o + 2, 2));
    add_pair(s, regular(6, 1.0, {o, 0.0}), regular(6, 1.0, {o + std::sqrt(3.0), 0.0}, 0.0));
    add_pair(s, regular(6, 1.0, {o, 5.0}), regular(6, 1.0, {o + 1.5, 5.0 + std::sqrt(3.0) / 2.0}));
    add_pair(s, regular(4, 1.0, {o, 8.0}, 0.25 * trig_detail::kPiHi), regular(4, 1.0, {o + 1.0, 8.0}, 0.0));
  }
  // Tiny overlaps and far from the origin.
  for (int k = 0; k < 8; ++k) {
    const Vec2 c{1.0e6 + 7.0 * k, -3.0e5};
    const Poly a = shifted(random_angular_polygon(rng, 5, 8, 1.0), c);
    Poly b = shifted(a, Vec2{0.0, 0.0});
    const Vec2 t = a[1] - a[0];
    const Vec2 out = Vec2{t.y, -t.x} * (1.0 / length(t));
    Poly m;
    for (const Vec2 v : a) m.push_back(v + (2.0 * dot(a[0] - v, out)) * out + (1e-9 * k) * (-1.0 * out));
    Poly mr(m.rbegin(), m.rend());
    add_pair(s, a, mr);
  }
  return s;
}

struct Full {
  std::vector<double> f[18];
  std::vector<std::int32_t> crossings;
  KernelFull view() {
    KernelFull k;
    double** dst[18] = {&k.area, &k.cx, &k.cy, &k.chx, &k.chy, &k.moment, &k.p1x, &k.p1y, &k.p2x,
                        &k.p2y, &k.nx, &k.ny, &k.cnx, &k.cny, &k.depth, &k.chord, &k.midx, &k.midy};
    for (int q = 0; q < 18; ++q) *dst[q] = f[q].data();
    k.crossings = crossings.data();
    return k;
  }
  explicit Full(std::size_t n) {
    for (auto& v : f) v.assign(n, 0.0);
    crossings.assign(n, 0);
  }
};

const char* kField[18] = {"area", "cx", "cy", "chord.x", "chord.y", "moment", "p1.x", "p1.y", "p2.x",
                          "p2.y", "normal.x", "normal.y", "chord_normal.x", "chord_normal.y", "depth", "L",
                          "mid.x", "mid.y"};

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every field of every pair k in [first, first + n) of s, at `level`, against
// the reference; returns the number of pairs compared that overlap.
// Kernel counters (fallbacks among them) are added to *stats when given.
int check(const Set& s, SimdLevel level, std::size_t first, std::size_t n, KernelStats* stats = nullptr) {
  NarrowOutput area_law, energy_law;
  Full full(n);
  KernelFull kf = full.view();
  narrow_pairs(s.b, s.i.data() + first, s.j.data() + first, n, ContactLaw::area_depth, level, area_law, &kf, stats);
  narrow_pairs(s.b, s.i.data() + first, s.j.data() + first, n, ContactLaw::energy_conserving, level, energy_law);
  int hits = 0, bad = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t i = s.i[first + k], j = s.j[first + k];
    ContactGeom g;
    const bool hit = pair_geometry(s.b, i, j, g);
    if (hit != (area_law.hit[k] != 0) || hit != (energy_law.hit[k] != 0)) {
      if (bad++ < 5) FAIL_CHECK("pair " << first + k << ": hit " << area_law.hit[k] << " reference " << hit);
      continue;
    }
    if (!hit) continue;
    ++hits;
    Overlap o;
    REQUIRE(overlap_convex(&s.b.world[s.b.vbegin[i]], s.b.vcount[i], &s.b.world[s.b.vbegin[j]], s.b.vcount[j], o));
    const double ref[18] = {o.area, o.centroid.x, o.centroid.y, o.chord.x, o.chord.y, o.moment, o.p1.x, o.p1.y,
                            o.p2.x, o.p2.y, g.normal.x, g.normal.y, g.chord_normal.x, g.chord_normal.y, g.depth,
                            g.chord, g.mid.x, g.mid.y};
    for (int q = 0; q < 18; ++q)
      if (!same(full.f[q][k], ref[q]) && bad++ < 5)
        FAIL_CHECK("pair " << first + k << " " << std::string(simd_name(level)) << ": " << kField[q] << " " << full.f[q][k]
                           << " reference " << ref[q]);
    if (full.crossings[k] != o.crossings && bad++ < 5) FAIL_CHECK("pair " << first + k << ": crossings");
    // What the step reads, for both laws.
    const double a1[6] = {area_law.area[k], area_law.nx[k], area_law.ny[k], area_law.px[k], area_law.py[k],
                          area_law.depth[k]};
    const double r1[6] = {g.area, g.normal.x, g.normal.y, g.point.x, g.point.y, g.depth};
    const double a2[6] = {energy_law.area[k], energy_law.nx[k], energy_law.ny[k], energy_law.px[k],
                          energy_law.py[k], energy_law.depth[k]};
    const double r2[6] = {g.area, g.chord_normal.x, g.chord_normal.y, g.mid.x, g.mid.y, g.chord};
    for (int q = 0; q < 6; ++q)
      if ((!same(a1[q], r1[q]) || !same(a2[q], r2[q])) && bad++ < 5)
        FAIL_CHECK("pair " << first + k << ": output " << q);
  }
  CHECK(bad == 0);
  return hits;
}

std::vector<SimdLevel> levels() { return test::simd_levels(); }

// Fallbacks allowed per pair compared. Measured: none in these batches at any
// level (random and degenerate, scalar, AVX2, AVX-512); the bounds leave
// room for rounding to differ on another compiler while catching a kernel
// that gives up on a whole class of pairs.
bool few_fallbacks(const KernelStats& st, std::size_t pairs, std::size_t per) {
  return st.fallbacks * static_cast<std::int64_t>(per) <= static_cast<std::int64_t>(pairs);
}

}  // namespace

// One test case per wide level, so that a level this CPU lacks shows as a
// skipped test case in doctest's summary (and its warning above), not as a pass.
TEST_CASE("the AVX2 kernels run on this CPU" * doctest::skip(!test::cpu_has(SimdLevel::avx2))) {
  const Set dense = random_set(200, 21, 5, 8, 0.72, 0.97);
  KernelStats st;
  CHECK(check(dense, SimdLevel::avx2, 0, dense.i.size(), &st) > 100);
  CHECK(st.batches > 0);  // the vector kernel ran, not only the fallback
  CHECK(few_fallbacks(st, dense.i.size(), 200));
}

TEST_CASE("the AVX-512 kernels run on this CPU" * doctest::skip(!test::cpu_has(SimdLevel::avx512))) {
  const Set dense = random_set(200, 21, 5, 8, 0.72, 0.97);
  KernelStats st;
  CHECK(check(dense, SimdLevel::avx512, 0, dense.i.size(), &st) > 100);
  CHECK(st.batches > 0);
  CHECK(few_fallbacks(st, dense.i.size(), 200));
}

TEST_CASE("resolve_simd returns what runs") {
  CHECK(resolve_simd(SimdLevel::scalar) == SimdLevel::scalar);
  const SimdLevel best = resolve_simd(SimdLevel::automatic);
  CHECK(best != SimdLevel::automatic);
  CHECK(resolve_simd(SimdLevel::avx512) == best);  // the widest level asks for the best there is
  CHECK(static_cast<int>(resolve_simd(SimdLevel::avx2)) <= static_cast<int>(SimdLevel::avx2));
  MESSAGE("this CPU runs " << std::string(simd_name(best)));
}

TEST_CASE("kernels equal the scalar reference on random batches") {
  const Set dense = random_set(600, 1, 5, 8, 0.72, 0.97);   // a dense-packing mix
  const Set wide = random_set(600, 2, 3, 16, 0.2, 1.0);     // any size, any depth
  const Set far = random_set(300, 3, 3, 12, 0.5, 1.0, {2.0e5, -7.0e4});
  for (const SimdLevel l : levels()) {
    const std::string level_name = simd_name(l);
    CAPTURE(level_name);
    KernelStats st;
    const int h1 = check(dense, l, 0, dense.i.size(), &st);
    const int h2 = check(wide, l, 0, wide.i.size(), &st);
    const int h3 = check(far, l, 0, far.i.size(), &st);
    CHECK(h1 > 300);  // most of them overlap: the comparison is not vacuous
    CHECK(h2 > 100);
    CHECK(h3 > 50);
    MESSAGE(level_name << ": " << st.fallbacks << " fallbacks in " << st.clips << " clips");
    CHECK(st.clips > 0);
    // A pair falls back to the scalar reference only when a clip edge cuts the
    // working polygon more than once, which needs a vertex within rounding of
    // the edge: rare in random batches. A kernel that gave up on a whole class
    // of pairs would pass the bit-for-bit comparison (the fallback is the
    // reference) and fail here.
    CHECK(few_fallbacks(st, dense.i.size() + wide.i.size() + far.i.size(), 200));
  }
}

TEST_CASE("kernels equal the scalar reference on degenerate batches") {
  const Set deg = degenerate_set();
  for (const SimdLevel l : levels()) {
    const std::string level_name = simd_name(l);
    CAPTURE(level_name);
    KernelStats st;
    CHECK(check(deg, l, 0, deg.i.size(), &st) > 40);
    MESSAGE(level_name << ": " << st.fallbacks << " fallbacks in " << deg.i.size() << " degenerate pairs");
    CHECK(few_fallbacks(st, deg.i.size(), 20));
  }
}

TEST_CASE("partial batches (tails) and every offset") {
  const Set dense = random_set(64, 7, 5, 8, 0.72, 0.97);
  const Set deg = degenerate_set();
  for (const SimdLevel l : levels()) {
    const std::string level_name = simd_name(l);
    CAPTURE(level_name);
    for (std::size_t n = 1; n <= 19; ++n)
      for (std::size_t first : {std::size_t{0}, std::size_t{3}, std::size_t{13}}) {
        check(dense, l, first, n);
        check(deg, l, first, n);
      }
  }
}

TEST_CASE("narrow_phase: every level and thread count gives the reference") {
  // 2000 candidate pairs (sorted keys, as the broad phase gives them), a few
  // of them excluded as bonded.
  const Set s = random_set(2000, 11, 5, 8, 0.6, 1.1);
  std::vector<std::uint64_t> pairs;
  for (std::size_t k = 0; k < s.i.size(); ++k) pairs.push_back(pair_key(s.i[k], s.j[k]));
  const std::vector<std::uint64_t> bonded{pairs[5], pairs[77], pairs[1500]};
  for (const SimdLevel l : levels())
    for (int threads : {1, 2}) {
      const std::string level_name = simd_name(l);
      CAPTURE(level_name);
      CAPTURE(threads);
      NarrowOutput out;
      narrow_phase(s.b, pairs, bonded, ContactLaw::area_depth, l, threads, out);
      int bad = 0, hits = 0;
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        ContactGeom g;
        const bool excluded = k == 5 || k == 77 || k == 1500;
        const bool hit = !excluded && pair_geometry(s.b, s.i[k], s.j[k], g);
        hits += hit;
        if (hit != (out.hit[k] != 0))
          ++bad;
        else if (hit && (!same(out.area[k], g.area) || !same(out.nx[k], g.normal.x) || !same(out.ny[k], g.normal.y) ||
                         !same(out.px[k], g.point.x) || !same(out.py[k], g.point.y) || !same(out.depth[k], g.depth)))
          ++bad;
      }
      CHECK(bad == 0);
      CHECK(hits > 1000);
    }
}
