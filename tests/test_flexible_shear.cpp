// The flexible boundary (the paper's circle, docs/model.md section 5) through
// a whole test: compaction ends with sigma3 on every side (the lateral stress
// applied by the boundary, the axial one carried by the platens), shearing
// starts from that isotropic state, and the peak friction angle is that of a
// granular sample. Before the platens were placed in compaction, the round
// sample met them only at the start of shearing, its axial stress fell to
// half of sigma3 at once and phi came out at 5-9 deg.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "app/campaign.hpp"
#include "app/scenario.hpp"
#include "format/checkpoint.hpp"
#include "format/protocol_blob.hpp"
#include "format/state_hash.hpp"
#include "protocol/biaxial.hpp"
#include "test_dir.hpp"

using namespace breccia;

namespace {

BiaxialSpec flexible_a() {
  Scenario sc = quick_scenario(paper_scenario());
  BiaxialSpec s = sc.test_spec('A', 1.0);
  s.boundary.kind = BoundaryKind::flexible;
  // Frictionless grains under a flexible boundary creep in shape before they
  // settle, and the perimeter's re-detection keeps a small sample vibrating
  // (docs/validation.md section 5): the quick scenario's step cap is too
  // short for them, and they may not meet the balance criterion at all.
  s.compaction.max_steps = 400000;
  return s;
}

}  // namespace

TEST_CASE("flexible boundary: shearing starts at sigma3 on every side") {
  BiaxialTest t(flexible_a());
  const double s3 = t.spec().compaction.sigma3;
  while (t.state().stage == Stage::compaction) t.run_stage(1 << 30);
  REQUIRE(t.state().stage == Stage::shear);
  const SampleGeometry g = t.geometry();
  INFO("sxx " << g.sxx_boundary << " Pa, syy " << g.syy_boundary << " Pa, converged "
              << t.state().compaction_converged);
  // Lateral: what the boundary applies, exactly the target once the ramp is over.
  CHECK(std::fabs(g.sxx_boundary - s3) <= 1e-9 * s3);
  // Axial: the internal stress tensor scaled by the applied lateral stress
  // (the reported axial stress), within the quick compaction's 3 % tolerance
  // plus 2 % for the vibrating state of a 60-grain sample. Before the fix it
  // was 0 in compaction and half of sigma3 a few steps into shearing.
  CHECK(std::fabs(g.syy_boundary - s3) <= 0.05 * s3);
  // The platens are there and carry load (the servo holds them near sigma3;
  // the vibration of a 60-grain sample moves their stress by several %).
  REQUIRE(t.world().walls.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) CHECK(std::fabs(t.world().walls[k].stress - s3) <= 0.15 * s3);
}

TEST_CASE("flexible boundary: the peak friction angle is that of the walls' test, within the samples' scatter") {
  const std::string dir = std::string(BRECCIA_BINARY_DIR) + "/test-flexible-shear";
  const TestResult flex = run_test(flexible_a(), true, dir + "/flexible", 1, 0, {});
  Scenario sc = quick_scenario(paper_scenario());
  const TestResult walls = run_test(sc.test_spec('A', 1.0), true, dir + "/walls", 1, 0, {});
  REQUIRE(flex.error.empty());
  REQUIRE(walls.error.empty());
  INFO("phi: flexible " << flex.phi_peak_deg << " deg, walls " << walls.phi_peak_deg << " deg");
  // The two boundaries make two different samples (shape, density) from the
  // same grains, so they agree only within the scatter between samples, which
  // is 3-7 deg at 60-150 grains (docs/validation.md section 5). The collapse
  // this guards against gave 5-9 deg.
  CHECK(flex.phi_peak_deg > 25.0);
  CHECK(std::fabs(flex.phi_peak_deg - walls.phi_peak_deg) < 7.0);
}

TEST_CASE("flexible boundary: a restart while a replaced perimeter's loads fade out gives the same bits") {
  const BiaxialSpec spec = flexible_a();
  auto hash_after = [](BiaxialTest& t, std::int64_t step) {
    while (t.world().step < step && t.state().stage != Stage::done) t.step();
    return state_hash(t.world());
  };
  // The first step mid-way through a fade, a few thousand steps in.
  BiaxialTest a(spec);
  while (a.world().step < 3000 || a.world().boundary.flex.prev_body.empty() ||
         (a.world().step - a.world().boundary.stage_start) % a.world().boundary.redetect_every < 10)
    a.step();
  REQUIRE(a.state().stage == Stage::compaction);
  const std::int64_t k = a.world().step, end = k + 3000;
  const std::string path = fresh_test_dir("flexible_shear", "restart") + "/ckpt.brc";
  save_checkpoint(path, a.world(), encode_protocol({a.spec(), a.state(), true}));
  BiaxialTest ref(spec);
  const std::uint64_t want = hash_after(ref, end);
  LoadedCheckpoint l = load_checkpoint(path);
  const ProtocolImage img = decode_protocol(l.protocol_blob);
  CHECK(img.state.flex.prev_body == a.world().boundary.flex.prev_body);
  BiaxialTest b(img.spec, std::move(l.world), img.state);
  INFO("restart at step " << k << ", compared at step " << end);
  CHECK(hash_after(b, end) == want);
}
