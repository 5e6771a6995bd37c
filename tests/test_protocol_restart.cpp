// Restart and replay of a biaxial test: stopping anywhere (mid-compaction,
// mid-shear, just after a bond breaks) and resuming from the checkpoint gives
// the uninterrupted run's bits; a run record of a test replays bit-identically.
#include <doctest/doctest.h>

#include <filesystem>

#include "app/campaign.hpp"
#include "format/checkpoint.hpp"
#include "format/protocol_blob.hpp"
#include "format/protocol_calls.hpp"
#include "format/replay.hpp"
#include "format/state_hash.hpp"

using namespace breccia;

namespace {

BiaxialSpec small_spec(char series) {
  BiaxialSpec s = quick_scenario(paper_scenario()).test_spec(series, 2.0);
  s.generation.count = 24;
  s.compaction.min_steps = 300;
  s.compaction.max_steps = 3000;
  s.shear.final_strain = 0.01;
  s.shear.strain_rate = 0.1;
  return s;
}

std::uint64_t run_to_end(BiaxialTest& t) {
  while (t.state().stage != Stage::done) t.step();
  return state_hash(t.world());
}

}  // namespace

TEST_CASE("a biaxial test resumed from a checkpoint ends with the uninterrupted run's hash") {
  for (const char series : {'A', 'B'}) {
    const BiaxialSpec spec = small_spec(series);
    BiaxialTest ref(spec);
    std::int64_t compaction_end = 0, first_break = -1;
    while (ref.state().stage != Stage::done) {
      const Stage st = ref.state().stage;
      ref.step();
      if (st == Stage::compaction && ref.state().stage != st) compaction_end = ref.world().step;
      if (first_break < 0 && !ref.world().breaks.empty()) first_break = ref.world().step;
    }
    const std::uint64_t want = state_hash(ref.world());
    const std::size_t want_breaks = ref.world().breaks.size();
    REQUIRE(compaction_end > 0);
    std::vector<std::int64_t> stops{compaction_end / 2, compaction_end, compaction_end + 50};
    if (first_break > 0) stops.push_back(first_break);
    const std::string path = std::string(BRECCIA_BINARY_DIR) + "/test-restart.brc";
    for (const std::int64_t k : stops) {
      INFO("series " << std::string(1, series) << ", stop at step " << k);
      BiaxialTest a(spec);
      while (a.world().step < k) a.step();
      save_checkpoint(path, a.world(), encode_protocol({a.spec(), a.state(), true}));
      LoadedCheckpoint l = load_checkpoint(path);
      const ProtocolImage p = decode_protocol(l.protocol_blob);
      BiaxialTest b(p.spec, std::move(l.world), p.state);
      CHECK(run_to_end(b) == want);
      CHECK(b.world().breaks.size() == want_breaks);
    }
  }
}

TEST_CASE("a run record of a biaxial test replays bit-identically, from the start and from a checkpoint") {
  const std::string dir = std::string(BRECCIA_BINARY_DIR) + "/test-record";
  std::filesystem::create_directories(dir);
  const std::string rec = dir + "/run.brr";
  const TestResult r = run_test(small_spec('B'), true, dir, 1, 0, {}, rec, 1000);
  REQUIRE(r.error.empty());
  const ReplayResult a = replay_record(rec, 0, apply_protocol_call);
  INFO(a.summary() << " " << a.error);
  CHECK(a.identical);
  CHECK(a.hashes_checked > 10);
  CHECK(a.calls_applied >= 1);  // the stage change to shearing
  const ReplayResult b = replay_record(rec, 1, apply_protocol_call);
  INFO(b.summary() << " " << b.error);
  CHECK(b.identical);
}
