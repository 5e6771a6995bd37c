// Oedometer compression (protocol/oedometer.hpp): each stage ends balanced at
// its stress within the tolerance, the void ratio is the box's and the cells'
// areas computed here on their own, the stages follow the list up and down;
// the same bits on 1 and 2 threads, at the scalar SIMD level and after a
// restart in the middle of a stage; bad settings refused naming the key.
#include <doctest/doctest.h>

#include <cstring>

#include <chrono>
#include <cmath>

#include "format/checkpoint.hpp"
#include "format/file_io.hpp"
#include "format/oedometer_blob.hpp"
#include "format/protocol_blob.hpp"
#include "format/state_hash.hpp"
#include "geom/polygon.hpp"
#include "protocol/oedometer.hpp"
#include "simd_levels.hpp"
#include "test_dir.hpp"

using namespace breccia;

namespace {

// A small box of series B grains, stiff contacts and dt from the assembly:
// 0.5 to 2 MPa, one stage per doubling, unloaded to 0.5 MPa.
OedometerSpec small_spec() {
  OedometerSpec s;
  s.base = paper_spec('B', 1e6);
  s.base.name = "oedo";
  s.base.generation.count = 24;
  s.base.generation.region = Region::box;
  s.base.material.kn = s.base.material.ks = 1e8;
  s.base.dt_critical_fraction = 0.2;
  s.base.breakage.strength = BondStrength{1.0e6, 1.0e7, 2.0e6, 1.6};
  s.base.compaction.friction = 0.0;
  s.base.compaction.min_steps = 500;
  s.base.compaction.max_steps = 20000;
  s.base.compaction.tolerance = 0.02;
  s.base.compaction.balance = 0.02;
  s.base.boundary.servo_integral = 0.0;
  s.base.boundary.max_wall_speed = 20.0;
  s.settings.stresses = log_stage_stresses(0.5e6, 2e6, 1);
  s.settings.tolerance = 0.02;
  s.settings.balance = 0.02;
  s.settings.min_stage_steps = 300;
  s.settings.max_stage_steps = 20000;
  return s;
}

std::uint64_t run_to_end(OedometerTest& t) {
  while (!t.done()) t.step();
  return state_hash(t.world());
}

// The cells' area from their vertices (the shoelace formula, here on its
// own), and the box's from its walls: e = A_box / A_solid - 1.
double cells_area(const World& w) {
  const Bodies& b = w.bodies;
  double a = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const std::int32_t v0 = b.vbegin[i], n = b.vcount[i];
    for (std::int32_t k = 0; k < n; ++k) {
      const Vec2 p = b.local[v0 + k], q = b.local[v0 + (k + 1) % n];
      a += 0.5 * (p.x * q.y - q.x * p.y);
    }
  }
  return a;
}

}  // namespace

TEST_CASE("an oedometer test: each stage balanced at its stress, e from the box and the cells' own areas") {
  const auto t0 = std::chrono::steady_clock::now();
  OedometerTest t(small_spec());
  REQUIRE(t.targets() == std::vector<double>{0.5e6, 1e6, 2e6, 1e6, 0.5e6});
  const double solids = cells_area(t.world());
  CHECK(t.state().solid_area == doctest::Approx(solids).epsilon(1e-9));
  CHECK(t.state().records.empty());
  // The first record is the generated assembly's grading: nothing broken.
  run_to_end(t);
  MESSAGE("dt " << t.world().config.dt << " steps " << t.world().step << " in "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s");
  const auto& rec = t.state().records;
  REQUIRE(rec.size() == 5);
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const OedometerRecord& r = rec[k];
    INFO("stage " << r.stage << " target " << r.target << " sigma_v " << r.sigma_v << " steps " << r.steps
                  << " e " << r.void_ratio << " K0 " << r.k0 << " broken " << r.bonds_broken << " Br "
                  << r.hardin_br);
    CHECK(r.stage == static_cast<int>(k));
    CHECK(r.unloading == (k >= 3));
    CHECK(r.balanced);
    // Balanced: the platen's stress within the stage's tolerance of its target.
    CHECK(std::fabs(r.sigma_v - r.target) <= 0.02 * r.target);
    CHECK(r.unbalanced <= 0.02);
    // Balanced, the bottom wall carries what the top platen does (no gravity,
    // frictionless lateral walls): within the tolerance and the imbalance.
    CHECK(r.sigma_v_bottom == doctest::Approx(r.sigma_v).epsilon(0.05));
    CHECK(r.k0 == doctest::Approx(r.sigma_h / r.sigma_v));
    CHECK(r.k0 > 0.0);
    CHECK(r.k0 < 2.0);
    CHECK(r.passing.size() == t.state().sieves.size());
    CHECK(r.passing.back() == doctest::Approx(100.0));
    if (k > 0) {
      CHECK(r.bonds_broken >= rec[k - 1].bonds_broken);
      CHECK(r.hardin_br >= rec[k - 1].hardin_br);
    }
  }
  // The last record is the sample now: e and n from the box and the cells.
  const auto& wl = t.world().walls;
  const double box = (-wl[1].offset - wl[3].offset) * (-wl[2].offset - wl[0].offset);
  CHECK(rec.back().void_ratio == doctest::Approx(box / solids - 1.0).epsilon(1e-9));
  CHECK(rec.back().porosity == doctest::Approx(1.0 - solids / box).epsilon(1e-9));
  CHECK(rec.back().porosity == doctest::Approx(rec.back().void_ratio / (1.0 + rec.back().void_ratio)));
  // Loading compresses, unloading swells a little (never more than it compressed).
  CHECK(rec[2].void_ratio < rec[0].void_ratio);
  CHECK(rec[4].void_ratio >= rec[2].void_ratio);
  CHECK(rec[4].void_ratio < rec[0].void_ratio);
}

TEST_CASE("an oedometer test: the same bits on 1 and 2 threads, at every SIMD level, after a restart mid-stage") {
  OedometerSpec spec = small_spec();
  spec.settings.stresses = {0.5e6, 1e6};
  OedometerTest ref(spec);
  const std::uint64_t want = run_to_end(ref);
  REQUIRE(ref.state().records.size() == 3);
  {
    OedometerSpec two = spec;
    two.base.step.threads = 2;
    OedometerTest t(two);
    CHECK(run_to_end(t) == want);
    two.base.step.threads = 1;
    for (const SimdLevel l : test::simd_levels()) {
      INFO("SIMD level " << static_cast<int>(l));
      two.base.step.simd = l;
      OedometerTest u(two);
      CHECK(run_to_end(u) == want);
    }
  }
  const std::string path = fresh_test_dir("oedometer", "restart") + "/ckpt.brc";
  // In the middle of the compaction and of the first loading stage.
  const std::int64_t end0 = ref.state().records[0].step, end1 = ref.state().records[1].step;
  for (const std::int64_t k : {end0 / 2, (end0 + end1) / 2 + 7}) {
    INFO("restart at step " << k << " (stages end at " << end0 << ", " << end1 << ")");
    OedometerTest a(spec);
    while (a.world().step < k) a.step();
    save_checkpoint(path, a.world(), encode_oedometer({a.spec(), a.state()}));
    LoadedCheckpoint l = load_checkpoint(path);
    const OedometerImage img = decode_oedometer(l.protocol_blob);
    CHECK(img.state.stage_steps == a.state().stage_steps);
    OedometerTest b(img.spec, std::move(l.world), img.state);
    CHECK(run_to_end(b) == want);
    REQUIRE(b.state().records.size() == ref.state().records.size());
    for (std::size_t r = 0; r < b.state().records.size(); ++r) {
      CHECK(b.state().records[r].void_ratio == ref.state().records[r].void_ratio);
      CHECK(b.state().records[r].passing == ref.state().records[r].passing);
    }
  }
}

TEST_CASE("the stage list: logarithmic, rising, unloaded down to the first stage or a stress set") {
  const std::vector<double> s = log_stage_stresses(0.25e6, 64e6, 2);
  REQUIRE(s.size() == 17);
  CHECK(s.front() == 0.25e6);
  CHECK(s.back() == 64e6);
  CHECK(s[2] == doctest::Approx(0.5e6));
  CHECK(s[1] == doctest::Approx(0.25e6 * std::sqrt(2.0)));
  // An end off the list: the last stage below it.
  CHECK(log_stage_stresses(1e6, 3e6, 1) == std::vector<double>{1e6, 2e6});
  OedometerSettings o;
  o.stresses = {1e6, 2e6, 4e6, 8e6};
  CHECK(oedometer_targets(o) == std::vector<double>{1e6, 2e6, 4e6, 8e6, 4e6, 2e6, 1e6});
  o.unload_to = 2e6;
  CHECK(oedometer_targets(o) == std::vector<double>{1e6, 2e6, 4e6, 8e6, 4e6, 2e6});
  o.unload_to = 3e6;
  CHECK(oedometer_targets(o) == std::vector<double>{1e6, 2e6, 4e6, 8e6, 4e6, 3e6});
}

TEST_CASE("an oedometer test is refused for a list that does not rise, a stress <= 0, bad tolerances, gravity") {
  auto refused = [](const OedometerSpec& s, const char* what) {
    CHECK_THROWS_WITH_AS(OedometerTest{s}, doctest::Contains(what), std::invalid_argument);
  };
  OedometerSpec s = small_spec();
  s.settings.stresses = {1e6, 2e6, 2e6};
  refused(s, "oedometer.stresses_mpa must rise");
  s.settings.stresses = {1e6, 0.5e6};
  refused(s, "oedometer.stresses_mpa must rise");
  s.settings.stresses = {-1e6, 1e6};
  refused(s, "oedometer.stresses_mpa must be > 0");
  s.settings.stresses = {1e6};
  refused(s, "two stages");
  s = small_spec();
  s.settings.tolerance = 0.0;
  refused(s, "oedometer.tolerance");
  s = small_spec();
  s.settings.balance = 2.0;
  refused(s, "oedometer.balance");
  s = small_spec();
  s.settings.max_stage_steps = 10;
  refused(s, "oedometer.max_stage_steps");
  s = small_spec();
  s.settings.unload_to = 4e6;
  refused(s, "oedometer.unload_to_mpa");
  s = small_spec();
  s.base.step.gravity = {0.0, -9.81};
  refused(s, "simulation.gravity");
  s = small_spec();
  s.base.boundary.kind = BoundaryKind::flexible;
  refused(s, "boundary.kind");
}

TEST_CASE("an oedometer blob round-trips, and a damaged one is refused without a crash") {
  OedometerSpec spec = small_spec();
  spec.seed_index = 3;
  OedometerTest t(spec);
  for (int k = 0; k < 300; ++k) t.step();
  const std::string blob = encode_oedometer({t.spec(), t.state()});
  const OedometerImage img = decode_oedometer(blob);
  CHECK(encode_oedometer(img) == blob);
  CHECK(img.spec.seed_index == 3);
  CHECK(img.state.sieves == t.state().sieves);
  CHECK(protocol_hash(blob) != 0);
  // The name, threads and SIMD level do not change the protocol hash.
  OedometerImage other = img;
  other.spec.base.name = "renamed";
  other.spec.base.step.threads = 2;
  CHECK(protocol_hash(encode_oedometer(other)) == protocol_hash(blob));
  other.spec.settings.tolerance = 0.03;
  CHECK(protocol_hash(encode_oedometer(other)) != protocol_hash(blob));
  for (const std::size_t cut : {std::size_t{4}, std::size_t{9}, blob.size() / 2, blob.size() - 1})
    CHECK_THROWS_AS(decode_oedometer(blob.substr(0, cut)), FileError);
  std::string bad = blob;
  bad[4] = 9;  // the version
  CHECK_THROWS_WITH_AS(decode_oedometer(bad), doctest::Contains("version"), FileError);
  CHECK_THROWS_AS(decode_oedometer("BIAX" + blob.substr(4)), FileError);
  // A vast stress count (the vector's length, then its first item, found by
  // their bytes) is refused before anything is allocated for it.
  const std::vector<double>& st = t.spec().settings.stresses;
  REQUIRE_FALSE(st.empty());
  const std::uint64_t n = st.size();
  std::string key(16, '\0');
  std::memcpy(key.data(), &n, 8);
  std::memcpy(key.data() + 8, &st[0], 8);
  const std::size_t at = blob.find(key);
  REQUIRE(at != std::string::npos);
  std::string vast = blob;
  const std::uint64_t huge = std::uint64_t{1} << 40;
  std::memcpy(vast.data() + at, &huge, 8);
  CHECK_THROWS_WITH_AS(decode_oedometer(vast), doctest::Contains("stress count"), FileError);
  // So is a vast length of the series' own blob (the 8 bytes before its tag).
  const std::size_t series_at = blob.find("BIAX");
  REQUIRE(series_at != std::string::npos);
  REQUIRE(series_at >= 12);
  vast = blob;
  std::memcpy(vast.data() + series_at - 8, &huge, 8);
  CHECK_THROWS_WITH_AS(decode_oedometer(vast), doctest::Contains("exceeds the blob"), FileError);
}
