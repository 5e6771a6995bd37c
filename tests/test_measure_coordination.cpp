// Coordination number with a hand-drawn rattler cascade, fragments by
// union-find, and breakage counts. All answers are small integers or ratios of
// them, so comparisons are exact (Approx at 1e-15 only for the divisions).
#include <doctest/doctest.h>

#include <stdexcept>
#include <utility>
#include <vector>

#include "geom/rng.hpp"
#include "geom/polygon.hpp"
#include "measure/breakage.hpp"
#include "measure/coordination.hpp"
#include "measure/fragments.hpp"

using namespace breccia;
using Pairs = std::vector<std::pair<int, int>>;

TEST_CASE("coordination: rattler cascade on a hand-drawn graph") {
  //   triangle 0-1-2, tail 2-3-4-5, node 6 isolated, node 7 touching 0 twice,
  //   and a self pair (1,1) that must be ignored.
  //   5 has 1 contact -> removed; then 4, then 3 (cascade); 6 has 0.
  //   7 has 2 contacts (both with 0) and stays when each contact counts.
  const Pairs c{{0, 1}, {1, 2}, {2, 0}, {2, 3}, {3, 4}, {4, 5}, {0, 7}, {7, 0}, {1, 1}};
  const CoordInput in{8, c};
  const Coordination r = coordination(in);
  CHECK(r.contacts == 8);
  CHECK(r.nodes == 8);
  CHECK(r.z == doctest::Approx(2.0).epsilon(1e-15));        // 2*8/8
  CHECK(r.rattlers == 4);                                    // 3, 4, 5, 6
  CHECK(r.z_no_rattlers == doctest::Approx(2.5).epsilon(1e-15));  // 2*5/4

  // Counting node pairs once: 7 has one neighbour and goes too.
  const Coordination d = coordination(in, 2, true);
  CHECK(d.contacts == 7);
  CHECK(d.z == doctest::Approx(1.75).epsilon(1e-15));
  CHECK(d.rattlers == 5);
  CHECK(d.z_no_rattlers == doctest::Approx(2.0).epsilon(1e-15));  // the triangle

  // With 3 contacts required: 1 and 3..7 have fewer at once (0 has 4, 2 has 3);
  // that leaves 0 and 2 with one contact each, so they go too.
  const Coordination e = coordination(in, 3);
  CHECK(e.rattlers == 8);
  CHECK(e.z_no_rattlers == 0.0);
}

TEST_CASE("coordination: removal order does not matter and a full lattice has no rattlers") {
  // Periodic 4 x 4 square lattice: Z = 4, no rattlers. Contacts shuffled.
  Pairs c;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      c.emplace_back(4 * i + j, 4 * i + (j + 1) % 4);
      c.emplace_back(4 * i + j, 4 * ((i + 1) % 4) + j);
    }
  Rng rng{7, 0};
  for (int k = static_cast<int>(c.size()) - 1; k > 0; --k) std::swap(c[k], c[rng.below(k + 1)]);
  const Coordination r = coordination({16, c});
  CHECK(r.z == 4.0);
  CHECK(r.z_no_rattlers == 4.0);
  CHECK(r.rattlers == 0);
  // Open chain 0-1-2: the ends have 1 contact, then the middle has 0: all go.
  const Pairs chain{{0, 1}, {1, 2}};
  const Coordination ch = coordination({3, chain});
  CHECK(ch.rattlers == 3);
  CHECK(ch.z == doctest::Approx(4.0 / 3.0).epsilon(1e-15));
  CHECK(coordination({0, {}}).z == 0.0);
  const Pairs bad{{0, 3}};
  CHECK_THROWS_AS(coordination({3, bad}), std::invalid_argument);
}

TEST_CASE("fragments: chains and cycles, canonical labels independent of bond order") {
  // 7 sub-particles: cycle 0-4-2-0, chain 5-3-6, 1 alone.
  // Smallest members 0, 1, 3 -> labels {0,2,4}: 0, {1}: 1, {3,5,6}: 2.
  const Pairs b{{5, 3}, {0, 4}, {3, 6}, {4, 2}, {2, 0}, {6, 6}};
  const std::vector<int> expect{0, 1, 0, 2, 0, 2, 2};
  const Fragments f = find_fragments(7, b);
  CHECK(f.count == 3);
  CHECK(f.label == expect);
  Pairs rev;
  for (auto it = b.rbegin(); it != b.rend(); ++it) rev.emplace_back(it->second, it->first);
  CHECK(find_fragments(7, rev).label == expect);
  CHECK(fragment_sizes(f) == std::vector<int>{3, 1, 3});

  const std::vector<double> area{1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0};
  CHECK(fragment_areas(f, area) == std::vector<double>{9.0, 2.0, 17.0});
  const auto d = fragment_equivalent_diameters(f, area);
  CHECK(d[2] == doctest::Approx(equivalent_diameter(17.0)).epsilon(1e-15));
  CHECK_THROWS_AS(fragment_areas(f, std::vector<double>{1.0}), std::invalid_argument);

  // Contacts between sub-particles mapped to fragments; internal ones dropped.
  const Pairs sub{{0, 2}, {1, 5}, {4, 6}, {3, 5}};
  CHECK(fragment_contacts(f, sub) == Pairs{{1, 2}, {0, 2}});

  // No bonds: every sub-particle its own fragment, labels = ids.
  const Fragments g = find_fragments(4, {});
  CHECK(g.count == 4);
  CHECK(g.label == std::vector<int>{0, 1, 2, 3});
  CHECK_THROWS_AS(find_fragments(3, Pairs{{0, 3}}), std::invalid_argument);
}

TEST_CASE("fragments: long shuffled chain and two interleaved cycles") {
  // Even ids form one cycle, odd ids another, bonds shuffled: labels 0 (even), 1 (odd).
  const int n = 20000;
  Pairs b;
  for (int i = 0; i < n; ++i) b.emplace_back(i, (i + 2) % n);
  Rng rng{99, 0};
  for (int k = n - 1; k > 0; --k) std::swap(b[k], b[rng.below(k + 1)]);
  const Fragments f = find_fragments(n, b);
  CHECK(f.count == 2);
  bool ok = true;
  for (int i = 0; i < n; ++i) ok = ok && f.label[i] == i % 2;
  CHECK(ok);
}

TEST_CASE("breakage summary counts") {
  // 3 bases (base 2 has no bonds: single sub-particle); 6 bonds.
  const std::vector<BondStatus> b{{0, kBondIntact, false}, {0, kBondTension, true},
                                  {0, kBondShear, true},   {1, kBondCompression, true},
                                  {1, kBondIntact, false}, {1, kBondIntact, true}};
  const BreakageSummary s = summarise_breakage(b, 3);
  CHECK(s.bonds == 6);
  CHECK(s.broken == 4);
  CHECK(s.tension == 1);
  CHECK(s.compression == 1);
  CHECK(s.shear == 1);
  CHECK(s.unknown_mode == 1);
  CHECK(s.bases == 3);
  CHECK(s.bases_broken == 2);
  CHECK(s.percent_broken() == doctest::Approx(400.0 / 6).epsilon(1e-15));
  CHECK(s.percent_bases_broken() == doctest::Approx(200.0 / 3).epsilon(1e-15));
  CHECK(s.percent_of_breaks(s.shear) == 25.0);
  CHECK(summarise_breakage({}, 0).percent_broken() == 0.0);
  CHECK_THROWS_AS(summarise_breakage(b, 1), std::invalid_argument);
}
