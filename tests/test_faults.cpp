// Hostile and faulty input that must change nothing and be named: the
// protocol state is covered by the protocol hash, non-finite states are
// never written or read as valid, replay refuses steps no chunk vouches for
// and checks every hash a chunk carries (the end chunk's final hash too), an
// unclosed record or an old one closed past its last hash is not
// "identical", and the energy-conserving law reports overlap depths, not
// chord lengths.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>
#include <xxhash.h>

#include "format/checkpoint.hpp"
#include "app/export_csv.hpp"
#include "format/protocol_blob.hpp"
#include "format/record.hpp"
#include "format/replay.hpp"
#include "sample_world.hpp"
#include "app/scenario.hpp"
#include "format/state_hash.hpp"
#include "geom/rng.hpp"
#include "step/build.hpp"
#include "step/contact_depth.hpp"
#include "scene.hpp"
#include "test_dir.hpp"

using namespace breccia;
namespace fs = std::filesystem;

namespace {

std::string test_dir(const char* name) {
  return fresh_test_dir("faults", name);
}

ProtocolImage paper_test() {
  return {paper_scenario().test_spec('A', 2.0), BiaxialState{}, true};
}

}  // namespace

TEST_CASE("the protocol hash covers the protocol state, and only what changes the future") {
  const ProtocolImage p = paper_test();
  const std::string a = encode_protocol(p);
  CHECK(protocol_hash("") == 0);  // a world without a protocol: nothing to add
  CHECK(protocol_hash(a) != 0);
  // sigma3 2 -> 2.5 MPa (the tampered checkpoint that resumed differently
  // while its state hash and `diff` said nothing changed).
  ProtocolImage q = p;
  q.spec.compaction.sigma3 = 2.5e6;
  const std::string b = encode_protocol(q);
  CHECK(protocol_hash(b) != protocol_hash(a));
  CHECK(protocol_difference(a, b) == "compaction.sigma3 (Pa) 2000000 -> 2500000");
  // The stage and controller state count too.
  q = p;
  q.state.stage_steps = 17;
  CHECK(protocol_difference(a, encode_protocol(q)).find("stage_steps 0 -> 17") != std::string::npos);
  q = p;
  q.spec.compaction.tolerance *= 2.0;
  CHECK(protocol_difference(a, encode_protocol(q)) == "other fields of the test's spec");
  // Name, threads and SIMD level never change the bits: same protocol hash.
  q = p;
  q.spec.name = "renamed";
  q.spec.step.threads = 7;
  q.spec.step.simd = SimdLevel::scalar;
  CHECK(protocol_hash(encode_protocol(q)) == protocol_hash(a));
  CHECK(protocol_difference(a, encode_protocol(q)).empty());
  CHECK(protocol_difference("", a) == "no protocol -> a protocol");
}

TEST_CASE("a non-finite state is never written, and is named by the reader's check") {
  World w = make_sample_world({.polygons = 3});
  step_world(w, 5);
  REQUIRE(validate_world(w).empty());
  World bad = w;
  bad.bodies.x[1] = -std::numeric_limits<double>::infinity();  // what a diverged step left behind
  CHECK(validate_world(bad).find("bodies.x[1] is not finite") != std::string::npos);
  CHECK_THROWS_WITH(encode_checkpoint(bad), doctest::Contains("not finite"));
  bad = w;
  bad.walls[0].stress = std::nan("");
  CHECK(validate_world(bad).find("walls") != std::string::npos);
  const std::string dir = test_dir("nonfinite");
  CHECK_THROWS(save_checkpoint(dir + "/x.brc", bad));
  CHECK_FALSE(fs::exists(dir + "/x.brc"));
  CHECK_THROWS(RecordWriter(dir + "/x.brr", bad, 1, 0));
}

namespace {

struct Edit {
  std::size_t index;
  std::int64_t step;
  std::vector<std::uint8_t> payload;
};

std::uint64_t seal(const std::vector<std::uint8_t>& head24, const std::vector<std::uint8_t>& payload) {
  XXH3_state_t* st = XXH3_createState();
  XXH3_64bits_reset(st);
  XXH3_64bits_update(st, head24.data(), 24);
  XXH3_64bits_update(st, payload.data(), payload.size());
  const std::uint64_t h = XXH3_64bits_digest(st);
  XXH3_freeState(st);
  return h;
}

/// The record rewritten with one chunk's step and payload replaced, every
/// checksum recomputed (a deliberate forgery, not a bit rot).
std::vector<std::uint8_t> forge(const std::vector<std::uint8_t>& file, const Edit& e) {
  const RecordReader r(file);
  std::vector<std::uint8_t> out(file.begin(), file.begin() + kRecordHeaderSize);
  for (std::size_t k = 0; k < r.chunks().size(); ++k) {
    const ChunkRef& c = r.chunks()[k];
    const auto old = r.payload(c);
    const std::vector<std::uint8_t> p = k == e.index ? e.payload : std::vector<std::uint8_t>(old.begin(), old.end());
    ByteWriter h;
    h.u32(static_cast<std::uint32_t>(c.type));
    h.u32(0);
    h.i64(k == e.index ? e.step : c.step);
    h.u64(p.size());
    h.u64(seal(h.bytes, p));
    out.insert(out.end(), h.bytes.begin(), h.bytes.end());
    out.insert(out.end(), p.begin(), p.end());
  }
  return out;
}

std::vector<std::uint8_t> small_record(const std::string& path, std::int64_t hash_every, int steps = 40) {
  World w = make_sample_world({.polygons = 3});
  RecordWriter rec(path, w, hash_every, 0);
  for (int k = 0; k < steps; ++k) {
    step_world(w);
    rec.after_step(w);
  }
  rec.close(w);
  return read_file(path, std::uint64_t{1} << 30);
}

}  // namespace

TEST_CASE("replay refuses steps that no chunk vouches for, instead of running them") {
  const std::string dir = test_dir("bounds");
  const auto file = small_record(dir + "/r.brr", 10);
  const RecordReader r(file);
  REQUIRE(r.complete());
  REQUIRE(replay_record(r).identical);
  const std::size_t end = r.chunks().size() - 1;
  REQUIRE(r.chunks()[end].type == ChunkType::end);
  REQUIRE(r.chunks()[end].step == 40);
  // End chunk at INT64_MAX, or with one bit of its step flipped: both used to
  // make replay step 1e11+ times. Now refused at once, naming the bound.
  const auto final_hash = r.payload(r.chunks()[end]);
  for (const std::int64_t bad : {std::numeric_limits<std::int64_t>::max(), std::int64_t{40} | (std::int64_t{1} << 40)}) {
    CAPTURE(bad);
    const ReplayResult x = replay_record(RecordReader(forge(file, {end, bad, {final_hash.begin(), final_hash.end()}})));
    CHECK_FALSE(x.identical);
    CHECK_FALSE(x.incomplete);
    CHECK(x.error.find("lies past step 50") != std::string::npos);
    CHECK(x.end_step <= 40);
  }
  // The same for a hash chunk placed far ahead.
  const std::size_t h1 = 1;
  REQUIRE(r.chunks()[h1].type == ChunkType::hash);
  const auto p = r.payload(r.chunks()[h1]);
  // (the chunks after it cut off: with them, the step going back is refused first)
  auto far = forge(file, {h1, 1000000000, {p.begin(), p.end()}});
  far.resize(r.chunks()[h1 + 1].offset);
  const ReplayResult y = replay_record(RecordReader(far));
  CHECK(y.error.find("lies past step 10") != std::string::npos);
  CHECK(replay_record(RecordReader(forge(file, {h1, 1000000000, {p.begin(), p.end()}}))).error.find("goes backwards") !=
        std::string::npos);
}

TEST_CASE("replay checks every hash a hash chunk carries") {
  const std::string dir = test_dir("hashes");
  const auto file = small_record(dir + "/r.brr", 10);
  const RecordReader r(file);
  const std::size_t h1 = 1;
  const auto orig = r.payload(r.chunks()[h1]);
  // Payload: u64 state hash, u64 layout hash, u32 count, count x u64.
  std::vector<std::uint8_t> arr(orig.begin(), orig.end());
  arr[8 + 8 + 4 + 8 * 3] ^= 1;  // one per-array hash
  const ReplayResult a = replay_record(RecordReader(forge(file, {h1, r.chunks()[h1].step, arr})));
  CHECK_FALSE(a.identical);
  CHECK(a.error.find("do not combine to its state hash") != std::string::npos);
  std::vector<std::uint8_t> lay(orig.begin(), orig.end());
  lay[8] ^= 1;  // the layout hash
  const ReplayResult b = replay_record(RecordReader(forge(file, {h1, r.chunks()[h1].step, lay})));
  CHECK_FALSE(b.identical);
  CHECK(b.error.find("layout hash") != std::string::npos);
}

TEST_CASE("a record that was not closed replays as incomplete, not identical") {
  const std::string dir = test_dir("unclosed");
  const auto file = small_record(dir + "/r.brr", 10);
  // Without its end chunk: what a killed writer leaves.
  const std::vector<std::uint8_t> cut(file.begin(),
                                      file.begin() + static_cast<std::ptrdiff_t>(RecordReader(file).chunks().back().offset));
  const RecordReader r(cut);
  REQUIRE_FALSE(r.complete());
  REQUIRE(r.tail_error().empty());  // every byte is a whole chunk: nothing looks wrong
  const ReplayResult x = replay_record(r);
  INFO(x.summary());
  CHECK_FALSE(x.identical);
  CHECK(x.incomplete);
  CHECK(x.hashes_checked == 4);
  CHECK(x.verified_step == 40);
  CHECK(x.summary().find("record not closed") != std::string::npos);
  // A header and its initial checkpoint only: nothing at all to verify.
  const std::vector<std::uint8_t> head(file.begin(),
                                       file.begin() + static_cast<std::ptrdiff_t>(RecordReader(file).chunks()[1].offset));
  const ReplayResult z = replay_record(RecordReader(head));
  CHECK_FALSE(z.identical);
  CHECK_FALSE(z.incomplete);
  CHECK(z.error.find("nothing to verify") != std::string::npos);
}

TEST_CASE("two unit squares overlapping by 0.1: depth 0.1 under both contact laws") {
  for (const ContactLaw law : {ContactLaw::area_depth, ContactLaw::energy_conserving}) {
    CAPTURE(static_cast<int>(law));
    World w;
    const auto m = add_material(w, Material{});
    add_polygon_body(w, test::square({0.0, 0.0}, 1.0), m);
    add_polygon_body(w, test::square({0.9, 0.0}, 1.0), m);
    w.config.law = law;
    w.config.gravity = {0.0, 0.0};
    w.config.dt = 1e-12;  // the bodies do not move measurably in one step
    step_world(w);
    REQUIRE(w.contacts.size() == 1);
    const double d = contact_depth(w.contacts, w.bodies, w.config.law, 0);
    CHECK(d == doctest::Approx(0.1).epsilon(1e-9));
    CHECK(w.stats.max_depth == doctest::Approx(0.1).epsilon(1e-9));
    // The force is unchanged: kn * stored depth (the chord, L = 1, under the
    // energy-conserving law; area / L = 0.1 under area_depth).
    CHECK(w.contacts.fn[0] == doctest::Approx(Material{}.kn * (law == ContactLaw::area_depth ? 0.1 : 1.0)));
    const std::string dir = test_dir("depth");
    export_csv(w, dir);
    std::ifstream f(dir + "/contacts.csv");
    std::string head, row;
    std::getline(f, head);
    std::getline(f, row);
    REQUIRE(head == "i,j,fn_N,ft_N,nx,ny,px_m,py_m,depth_m,area_m2");
    std::vector<std::string> cols;
    for (std::size_t a = 0, b; a <= row.size(); a = b + 1) {
      b = row.find(',', a);
      if (b == std::string::npos) b = row.size();
      cols.push_back(row.substr(a, b - a));
    }
    REQUIRE(cols.size() == 10);
    CHECK(std::stod(cols[8]) == doctest::Approx(0.1).epsilon(1e-9));
  }
}

TEST_CASE("forged records (one bit flipped, every checksum recomputed): each refused or diverged") {
  const std::string dir = test_dir("forgeries");
  const auto file = small_record(dir + "/r.brr", 10);
  const RecordReader r(file);
  const std::size_t end = r.chunks().size() - 1;
  Rng rng{2024, 0};
  int diverged = 0, refused = 0;
  for (int t = 0; t < 300; ++t) {
    const std::size_t k = 1 + rng.below(static_cast<std::uint32_t>(r.chunks().size() - 1));
    const ChunkRef& c = r.chunks()[k];
    const auto p = r.payload(c);
    Edit e{k, c.step, {p.begin(), p.end()}};
    const bool step_field = e.payload.empty() || rng.below(2) == 0;
    if (step_field)
      e.step ^= std::int64_t{1} << rng.below(63);
    else
      e.payload[rng.below(static_cast<std::uint32_t>(e.payload.size()))] ^= static_cast<std::uint8_t>(1u << rng.below(8));
    CAPTURE(k);
    CAPTURE(step_field);
    const ReplayResult x = replay_record(RecordReader(forge(file, e)));
    INFO(x.summary());
    CHECK(x.end_step <= 50);  // never past the record's next hash multiple
    // Every forgery is caught: the end chunk's final hash covers its step too.
    CHECK_FALSE(x.identical);
    CHECK_FALSE(x.incomplete);
    CHECK_FALSE(x.unverified_end);
    if (x.diverged) {
      ++diverged;
    } else {
      CHECK_FALSE(x.error.empty());
      ++refused;
    }
    if (k == end && step_field && e.step > 40 && e.step <= 50) CHECK(x.diverged);
  }
  CHECK(diverged + refused == 300);
  MESSAGE("300 forgeries: " << diverged << " diverged, " << refused << " refused");
}

namespace {

/// The record as a version 2 writer left it: the same chunks, the end chunk
/// empty (no final hash), the header saying version 2.
std::vector<std::uint8_t> as_version2(const std::vector<std::uint8_t>& file) {
  const RecordReader r(file);
  const std::size_t end = r.chunks().size() - 1;
  std::vector<std::uint8_t> out = forge(file, {end, r.chunks()[end].step, {}});
  out[16] = 2;  // format version (u32 at byte 16), then the header hash again
  const std::uint64_t h = XXH3_64bits(out.data(), kRecordHeaderSize - 8);
  for (int k = 0; k < 8; ++k) out[kRecordHeaderSize - 8 + k] = static_cast<std::uint8_t>(h >> (8 * k));
  return out;
}

}  // namespace

TEST_CASE("a record closes with its final state's hash: the steps after the last hash chunk are vouched for") {
  const std::string dir = test_dir("final_hash");
  // 47 steps, a hash every 10: the last hash chunk is at step 40.
  const auto file = small_record(dir + "/r.brr", 10, 47);
  const RecordReader r(file);
  REQUIRE(r.header().format_version == kRecordFormatVersion);
  REQUIRE(r.has_final_hash());
  const std::size_t end = r.chunks().size() - 1;
  REQUIRE(r.chunks()[end].step == 47);
  REQUIRE(r.chunks()[end - 1].type == ChunkType::hash);
  REQUIRE(r.chunks()[end - 1].step == 40);
  const ReplayResult ok = replay_record(r);
  INFO(ok.summary());
  CHECK(ok.identical);
  CHECK(ok.hashes_checked == 5);  // 4 hash chunks and the final hash
  CHECK(ok.verified_step == 47);
  // The end moved to any other step within the last interval: the final hash
  // differs (it used to pass as bit-identical).
  for (const std::int64_t moved : {41, 46, 48, 50}) {
    CAPTURE(moved);
    const auto p = r.payload(r.chunks()[end]);
    const ReplayResult x = replay_record(RecordReader(forge(file, {end, moved, {p.begin(), p.end()}})));
    CHECK(x.diverged);
    CHECK(x.divergent_step == moved);
  }
  // A version 3 end chunk without its hash is refused as corrupt.
  const RecordReader bare(forge(file, {end, 47, {}}));
  CHECK(bare.tail_corrupt());
  CHECK_FALSE(bare.complete());
  const ReplayResult b = replay_record(bare);
  CHECK_FALSE(b.identical);
  CHECK_FALSE(b.incomplete);
  CHECK(b.error.find("the end chunk carries no final state hash") != std::string::npos);
  // A writer destroyed without close() had no final state to hash: not closed.
  {
    World w = make_sample_world({.polygons = 3});
    RecordWriter rec(dir + "/dropped.brr", w, 10, 0);
    step_world(w, 10);
    rec.after_step(w);
  }
  const RecordReader dropped(dir + "/dropped.brr");
  CHECK_FALSE(dropped.complete());
  CHECK(dropped.tail_error().empty());
  CHECK(replay_record(dropped).incomplete);
  // A step going back in a checksum-valid chunk is no cut-off write: refused.
  const auto p2 = r.payload(r.chunks()[2]);
  const ReplayResult back = replay_record(RecordReader(forge(file, {2, 8, {p2.begin(), p2.end()}})));
  CHECK_FALSE(back.incomplete);
  CHECK(back.error.find("the record is corrupt: chunk step 8 goes backwards") != std::string::npos);
}

TEST_CASE("a version 2 record is read honestly: its steps after the last hash are said not to be vouched for") {
  const std::string dir = test_dir("version2");
  const auto old = as_version2(small_record(dir + "/r.brr", 10, 47));
  const RecordReader r(old);
  REQUIRE(r.header().format_version == 2);
  REQUIRE(r.complete());
  CHECK_FALSE(r.has_final_hash());
  const ReplayResult x = replay_record(r);
  INFO(x.summary());
  CHECK_FALSE(x.identical);
  CHECK_FALSE(x.diverged);
  CHECK(x.error.empty());
  CHECK(x.unverified_end);
  CHECK(x.unverified_steps == 7);
  CHECK(x.summary() ==
        "replay: closed without a final hash (a version 2 record): its last 7 steps (40 to 47) are not vouched for "
        "by any hash; the 4 hashes before them all matched");
  // One whose end lies on a matched hash, with nothing after it, is still
  // bit-identical: every step of it is vouched for.
  const RecordReader even(as_version2(small_record(dir + "/even.brr", 10, 40)));
  const ReplayResult y = replay_record(even);
  INFO(y.summary());
  CHECK(y.identical);
  CHECK_FALSE(y.unverified_end);
  // A version 2 end chunk that is not empty breaks that version's rules.
  const RecordReader v3(small_record(dir + "/v3.brr", 10, 47));
  const auto tail = v3.payload(v3.chunks().back());
  CHECK(RecordReader(forge(old, {r.chunks().size() - 1, 47, {tail.begin(), tail.end()}})).tail_corrupt());
}
