// Run records (.brr): write then replay bit-identically (from the start and
// from an embedded checkpoint); a state perturbed by one ulp is reported at
// the step it happened, naming the array and the index; truncated and
// bit-flipped records give back every complete chunk before the damage.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>
#include <xxhash.h>

#include <cereal/archives/portable_binary.hpp>
#include <sstream>

#include "format/call_registry.hpp"
#include "format/calls.hpp"
#include "format/protocol_calls.hpp"
#include "format/record.hpp"
#include "format/replay.hpp"
#include "sample_world.hpp"
#include "format/state_hash.hpp"
#include "test_dir.hpp"

using namespace breccia;
namespace fs = std::filesystem;

namespace {

constexpr std::int64_t kShearStep = 2000;

std::string test_dir(const char* name) {
  return fresh_test_dir("record", name);
}

struct Run {
  int polygons = 30;
  std::int64_t steps = 2600;
  std::int64_t hash_every = 10, checkpoint_every = 500;
  std::int64_t perturb_step = -1;  ///< after this step, body 7's x moves by one ulp (not journalled)
  std::int32_t perturb_body = 7;
};

/// A driver loop as a program would write it: journalled wall changes and
/// step requests, after_step() after every step.
World driven_run(const std::string& path, const Run& run) {
  SampleWorldSpec spec;
  spec.polygons = run.polygons;
  World w = make_sample_world(spec);
  RecordWriter rec(path, w, run.hash_every, run.checkpoint_every, "initial-blob");
  while (w.step < run.steps) {
    if (w.step % 1000 == 0) rec.record_call(kCallStep, encode_step_args(std::min<std::int64_t>(1000, run.steps - w.step)));
    if (w.step == kShearStep) {
      for (const SetWallArgs a : {SetWallArgs{1, WallMode::velocity, 0.05}, SetWallArgs{2, WallMode::stress, 5.0e3}}) {
        set_wall(w, a);
        rec.record_call(kCallSetWall, encode_set_wall_args(a));
      }
    }
    step_world(w);
    if (w.step == run.perturb_step) {
      double& x = w.bodies.x[run.perturb_body];
      x = std::nextafter(x, std::numeric_limits<double>::infinity());
    }
    rec.after_step(w);
  }
  rec.close(w);
  return w;
}

std::vector<std::uint8_t> read_all(const std::string& path) { return read_file(path, std::uint64_t{1} << 30); }

std::uint64_t chunk_hash(const std::uint8_t* head24, const std::vector<std::uint8_t>& payload) {
  XXH3_state_t* st = XXH3_createState();
  XXH3_64bits_reset(st);
  XXH3_64bits_update(st, head24, 24);
  XXH3_64bits_update(st, payload.data(), payload.size());
  const std::uint64_t h = XXH3_64bits_digest(st);
  XXH3_freeState(st);
  return h;
}

/// The record with chunk `index`'s payload replaced (and correctly resealed),
/// as a writer with that state would have written it.
std::vector<std::uint8_t> with_chunk_replaced(const std::vector<std::uint8_t>& file, const RecordReader& r,
                                              std::size_t index, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> out(file.begin(), file.begin() + kRecordHeaderSize);
  for (std::size_t k = 0; k < r.chunks().size(); ++k) {
    const ChunkRef& c = r.chunks()[k];
    const auto old = r.payload(c);
    const std::vector<std::uint8_t> p = k == index ? payload : std::vector<std::uint8_t>(old.begin(), old.end());
    ByteWriter h;
    h.u32(static_cast<std::uint32_t>(c.type));
    h.u32(0);
    h.i64(c.step);
    h.u64(p.size());
    h.u64(chunk_hash(h.bytes.data(), p));
    out.insert(out.end(), h.bytes.begin(), h.bytes.end());
    out.insert(out.end(), p.begin(), p.end());
  }
  return out;
}

}  // namespace

TEST_CASE("a record replays bit-identically, from the start and from an embedded checkpoint") {
  const std::string dir = test_dir("identical");
  const std::string path = dir + "/run.brr";
  const World final_world = driven_run(path, {});

  const RecordReader rec(path);
  CHECK(rec.complete());
  CHECK(rec.tail_error().empty());
  CHECK(rec.header().hash_every == 10);
  CHECK(rec.header().checkpoint_every == 500);
  const auto cks = rec.checkpoint_chunks();
  REQUIRE(cks.size() == 6);  // initial + 500, 1000, ..., 2500
  CHECK(rec.chunks()[cks[0]].step == 0);
  CHECK(rec.chunks()[cks[3]].step == 1500);
  CHECK(rec.checkpoint(rec.chunks()[cks[0]]).protocol_blob == "initial-blob");

  std::string blob_seen;
  const ReplayResult r = replay_record(rec, 0, apply_builtin_call,
                                       [&](World&, std::string_view blob) { blob_seen = blob; });
  INFO(r.summary());
  CHECK(r.identical);
  CHECK(blob_seen == "initial-blob");
  CHECK(r.hashes_checked == 260 + 5 + 1);  // hash chunks, checkpoints, the final hash
  CHECK(r.checkpoints_checked == 5);
  CHECK(r.calls_applied == 2);
  CHECK(r.end_step == 2600);
  CHECK(r.summary() == "replay: bit-identical (266 hashes checked)");

  const ReplayResult k3 = replay_record(path, 3);
  INFO(k3.summary());
  CHECK(k3.identical);
  CHECK(k3.start_step == 1500);
  CHECK(k3.hashes_checked == 110 + 2 + 1);

  CHECK_FALSE(replay_record(rec, 6).identical);  // no such checkpoint
  CHECK(replay_record(rec, 6).error.find("no embedded checkpoint 6") != std::string::npos);

  // load_any_state reads the last embedded checkpoint of a record.
  const LoadedCheckpoint last = load_any_state(path);
  CHECK(last.world.step == 2500);
  (void)final_world;
}

TEST_CASE("a one-ulp perturbation is reported at its step, naming bodies.x and the index") {
  SUBCASE("at a step with a recorded checkpoint: the index comes from it") {
    const std::string path = test_dir("perturbed_at_checkpoint") + "/run.brr";
    driven_run(path, {.perturb_step = 1500, .perturb_body = 7});
    const ReplayResult r = replay_record(path);
    MESSAGE(r.summary());
    CHECK_FALSE(r.identical);
    CHECK(r.diverged);
    CHECK(r.divergent_step == 1500);
    CHECK(r.array == "bodies.x");
    CHECK(r.index == 7);
    CHECK(r.index_step == 1500);
    CHECK(r.recorded_value == std::nextafter(r.replayed_value, std::numeric_limits<double>::infinity()));
    CHECK(r.summary().find("diverged at step 1500: array bodies.x, index 7") != std::string::npos);
  }
  SUBCASE("between checkpoints: the step and array from the hashes, the index from the next checkpoint") {
    const std::string path = test_dir("perturbed_between") + "/run.brr";
    driven_run(path, {.perturb_step = 1230, .perturb_body = 7});
    const ReplayResult r = replay_record(path);
    MESSAGE(r.summary());
    CHECK(r.diverged);
    CHECK(r.divergent_step == 1230);
    CHECK(r.array.rfind("bodies.x", 0) == 0);
    CHECK(r.index_step == 1500);
    CHECK(r.index >= 0);
  }
  SUBCASE("in a recorded checkpoint") {
    const std::string path = test_dir("perturbed_checkpoint") + "/clean.brr";
    driven_run(path, {});
    const auto file = read_all(path);
    const RecordReader rec(path);
    const std::size_t k = rec.checkpoint_chunks()[2];  // step 1000
    LoadedCheckpoint c = rec.checkpoint(rec.chunks()[k]);
    c.world.bodies.x[11] = std::nextafter(c.world.bodies.x[11], -1.0);
    const auto bytes = with_chunk_replaced(file, rec, k, encode_checkpoint(c.world, c.protocol_blob));
    write_file_atomic(fs::path(path).replace_filename("bad.brr").string(), bytes);  // for a look with the CLI
    const RecordReader bad(bytes, "bad");
    REQUIRE(bad.complete());
    const ReplayResult r = replay_record(bad);
    MESSAGE(r.summary());
    CHECK(r.diverged);
    CHECK(r.divergent_step == 1000);
    CHECK(r.array == "bodies.x");
    CHECK(r.index == 11);
  }
}

TEST_CASE("calls that replay does not know are reported, not ignored") {
  const std::string dir = test_dir("calls");
  const std::string path = dir + "/custom.brr";
  {
    World w = make_sample_world({.polygons = 3});
    RecordWriter rec(path, w, 5, 0);
    step_world(w, 5);
    rec.after_step(w);
    rec.record_call("protocol.stage", "compact");
    CHECK_THROWS_AS(rec.record_call(1, "late", ""), std::invalid_argument);  // steps never go back
    CHECK_THROWS_AS(rec.record_call("bad name", ""), std::invalid_argument);
    step_world(w, 5);
    rec.after_step(w);
    rec.close(w);
  }
  const ReplayResult r = replay_record(path);
  CHECK_FALSE(r.identical);
  CHECK(r.error.find("unknown call \"protocol.stage\" at step 5") != std::string::npos);
  // A callback that knows it replays the record.
  int seen = 0;
  const ReplayResult ok = replay_record(path, 0, [&](World& w, const CallChunk& c) {
    if (c.name == "protocol.stage") {
      CHECK(c.args == "compact");
      CHECK(w.step == 5);
      ++seen;
    } else {
      apply_builtin_call(w, c);
    }
  });
  CHECK(ok.identical);
  CHECK(seen == 1);
  CHECK(ok.hashes_checked == 3);
}

TEST_CASE("a truncated record gives back every complete chunk before the cut") {
  const std::string dir = test_dir("truncated");
  const std::string path = dir + "/small.brr";
  driven_run(path, {.polygons = 3, .steps = 200, .hash_every = 25, .checkpoint_every = 100});
  const auto full = read_all(path);
  const RecordReader whole(path);
  REQUIRE(whole.complete());
  const auto& chunks = whole.chunks();
  MESSAGE("small record: " << full.size() << " bytes, " << chunks.size() << " chunks");
  for (std::size_t n = 0; n < full.size(); ++n) {
    std::vector<std::uint8_t> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    if (n < kRecordHeaderSize) {
      CHECK_THROWS_AS(RecordReader(std::move(cut)), FileError);
      continue;
    }
    const RecordReader r(std::move(cut));
    std::size_t expect = 0;
    while (expect < chunks.size() && chunks[expect].offset + kChunkHeaderSize + chunks[expect].length <= n) ++expect;
    CHECK(r.chunks().size() == expect);
    CHECK_FALSE(r.complete());
    const std::uint64_t boundary = expect < chunks.size() ? chunks[expect].offset : full.size();
    CHECK(r.valid_end() == boundary);
    CHECK(r.tail_error().empty() == (n == boundary));
    if (!r.tail_error().empty()) CHECK(r.tail_error().find("truncated") != std::string::npos);
  }
  // The replay of a record cut in the middle verifies what is there, and
  // says that it is not the whole run: not "identical", but "incomplete".
  const std::size_t mid = chunks[chunks.size() / 2].offset + 40;
  const RecordReader half(std::vector<std::uint8_t>(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(mid)));
  const ReplayResult r = replay_record(half);
  INFO(r.summary());
  CHECK_FALSE(r.identical);
  CHECK(r.incomplete);
  CHECK_FALSE(r.diverged);
  CHECK(r.summary().find("record not closed") != std::string::npos);
  CHECK_FALSE(r.record_warning.empty());
  CHECK(r.hashes_checked > 0);
  CHECK(r.verified_step > 0);
}

TEST_CASE("random bit flips in a record: header refused, chunks recovered up to the flipped one") {
  const std::string dir = test_dir("flips");
  const std::string path = dir + "/small.brr";
  driven_run(path, {.polygons = 3, .steps = 200, .hash_every = 25, .checkpoint_every = 100});
  const auto full = read_all(path);
  const RecordReader whole(path);
  const auto& chunks = whole.chunks();
  Rng rng{99, 0};
  for (int t = 0; t < 500; ++t) {
    auto b = full;
    const std::size_t at = (t % 5 == 0) ? rng.below(kRecordHeaderSize) : rng.below(static_cast<std::uint32_t>(b.size()));
    b[at] ^= static_cast<std::uint8_t>(1u << rng.below(8));
    CAPTURE(at);
    if (at < kRecordHeaderSize) {
      CHECK_THROWS_AS(RecordReader(std::move(b)), FileError);
      continue;
    }
    std::size_t hit = 0;
    while (chunks[hit].offset + kChunkHeaderSize + chunks[hit].length <= at) ++hit;
    const RecordReader r(std::move(b));
    CHECK(r.chunks().size() == hit);
    CHECK(r.valid_end() == chunks[hit].offset);
    CHECK_FALSE(r.tail_error().empty());
    CHECK_FALSE(r.complete());
  }
}

TEST_CASE("record headers: wrong magic, future version, foreign endianness") {
  const std::string dir = test_dir("header");
  const std::string path = dir + "/h.brr";
  driven_run(path, {.polygons = 2, .steps = 20, .hash_every = 10, .checkpoint_every = 0});
  const auto good = read_all(path);
  auto expect_error = [](std::vector<std::uint8_t> b, const char* text) {
    try {
      RecordReader r(std::move(b));
      FAIL("accepted");
    } catch (const FileError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(text) != std::string::npos);
    }
  };
  auto b = good;
  b[3] ^= 1;
  expect_error(b, "bad magic");
  // A flipped version byte is a damaged header (its hash covers the
  // version), not a newer format; a sealed header of version 9 is newer.
  b = good;
  b[16] = 9;
  expect_error(b, "run record header checksum mismatch (the header is damaged)");
  auto reseal = [](std::vector<std::uint8_t>& v) {
    const std::uint64_t h = xxh3(std::span<const std::uint8_t>(v).first(kRecordHeaderSize - 8));
    for (int k = 0; k < 8; ++k) v[kRecordHeaderSize - 8 + k] = static_cast<std::uint8_t>(h >> (8 * k));
  };
  reseal(b);
  expect_error(b, "run record format version 9");
  expect_error(b, "is newer than this library supports");
  // A changed header size: damaged; sealed, it names the version's size.
  b = good;
  b[20] = 81;
  expect_error(b, "header is damaged");
  reseal(b);
  const std::string size_msg = "bad run record header size 81 (format version " +
                               std::to_string(kRecordFormatVersion) + " run record headers are 80 bytes)";
  expect_error(b, size_msg.c_str());
  b = good;
  b[12] = 0x0A;
  b[13] = 0x0B;
  b[14] = 0x0C;
  b[15] = 0x0D;
  expect_error(b, "big-endian");
  // A checkpoint is not a record (and says so).
  expect_error(encode_checkpoint(make_sample_world({.polygons = 2})), "checkpoint");
}

TEST_CASE("journalled call arguments are little-endian bytes, and version 1 protocol_state still applies") {
  // The codec's bytes, whatever the host: least significant byte first.
  std::vector<std::int32_t> ids{1, -2};
  const std::string a = CallArgs().i32(0x01020304).f64(1.0).array(ids.data(), 2).array(static_cast<const double*>(nullptr), 0).str();
  const std::vector<std::uint8_t> want{4, 3, 2, 1, 0, 0, 0, 0, 0, 0, 0xf0, 0x3f, 1, 2, 0, 0, 0, 0, 0, 0, 0,
                                       1, 0, 0, 0, 0xfe, 0xff, 0xff, 0xff, 0};
  CHECK(std::vector<std::uint8_t>(a.begin(), a.end()) == want);
  CallArgsReader r("test", a);
  CHECK(r.i32("i") == 0x01020304);
  CHECK(r.f64("f") == 1.0);
  std::vector<std::int32_t> back;
  CHECK(r.array(back, "ids"));
  CHECK(back == ids);
  std::vector<double> none{7.0};
  CHECK_FALSE(r.array(none, "absent"));
  CHECK(none.empty());
  r.done();
  CHECK_THROWS_WITH_AS(CallArgsReader("test", a.substr(0, 6)).i64("x"), doctest::Contains("call \"test\""), FileError);

  // Every registered call checks its arguments against its typed list.
  const CallSpec* sw = find_call("set_wall");
  REQUIRE(sw != nullptr);
  CHECK_NOTHROW(check_call_args(*sw, encode_set_wall_args({1, WallMode::stress, 2.0})));
  CHECK_THROWS_WITH_AS(check_call_args(*sw, encode_set_wall_args({1, WallMode::stress, 2.0}) + "x"),
                       doctest::Contains("unexpected bytes"), FileError);

  // A version 1 record's protocol_state: cereal's portable-binary image.
  World w = make_sample_world({.polygons = 3});
  REQUIRE(!w.walls.empty());
  std::ostringstream os(std::ios::binary);
  {
    cereal::PortableBinaryOutputArchive ar(os);
    std::uint32_t nw = static_cast<std::uint32_t>(w.walls.size()), nm = static_cast<std::uint32_t>(w.materials.size());
    ar(nw, nm);
    for (Wall q : w.walls) {
      q.velocity = 0.125;
      std::uint8_t mode = static_cast<std::uint8_t>(q.mode);
      ar(q.normal.x, q.normal.y, q.offset, q.velocity, mode, q.target_stress, q.servo_alpha, q.max_speed, q.span_a,
         q.span_b, q.length, q.material, q.mu, q.force_n, q.force_t, q.contacts, q.stress);
    }
    for (Material m : w.materials) ar(m.density, m.kn, m.ks, m.mu);
  }
  CallChunk v1{w.step, "protocol_state", os.str(), 1};
  apply_call(w, v1);
  for (const Wall& q : w.walls) CHECK(q.velocity == 0.125);
  // The same call in this version's codec round-trips.
  World u = make_sample_world({.polygons = 3});
  apply_call(u, CallChunk{u.step, "protocol_state", encode_protocol_state(w)});
  for (const Wall& q : u.walls) CHECK(q.velocity == 0.125);
}
