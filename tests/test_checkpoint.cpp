// Checkpoints (.brc): round trip, restart determinism in a fresh process,
// rejection of every truncation and of random bit flips, wrong magic, future
// version, foreign endianness, and kill -9 while checkpoints are being written.
//
// The child processes are this same executable started again with
// BRECCIA_CKPT_CHILD set: a static initialiser does the child's work and exits
// before doctest's main runs, so each child is a genuinely fresh process.
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "format/calls.hpp"
#include "format/checkpoint.hpp"
#include "format/diff.hpp"
#include "sample_world.hpp"
#include "format/state_arrays.hpp"
#include "format/state_hash.hpp"
#include "test_dir.hpp"

using namespace breccia;
namespace fs = std::filesystem;

namespace {

// The driver of the restart test: gravity deposition, then from step 2000 the
// right wall moves in and the top wall is servo-controlled (mid-"shear").
constexpr std::int64_t kShearStep = 2000;
constexpr std::int64_t kTotalSteps = 2600;

void apply_schedule(World& w) {
  if (w.step == kShearStep) {
    set_wall(w, {1, WallMode::velocity, 0.05});
    set_wall(w, {2, WallMode::stress, 5.0e3});
  }
}

void run_to(World& w, std::int64_t step) {
  while (w.step < step) {
    apply_schedule(w);
    step_world(w);
  }
}

std::string test_dir(const char* name) {
  return fresh_test_dir("checkpoint", name);
}

// ---- child processes ------------------------------------------------------------
int child_main(const std::string& spec) {
  try {
    if (spec.rfind("loop:", 0) == 0) {
      // Writes checkpoints to the same name forever, until killed.
      const std::string path = spec.substr(5);
      World w = make_sample_world();
      for (;;) {
        step_world(w, 3);
        save_checkpoint(path, w, "child-blob step " + std::to_string(w.step));
      }
    }
    if (spec.rfind("resume:", 0) == 0) {
      // resume:<in>|<out>|<steps>
      const std::string rest = spec.substr(7);
      const auto a = rest.find('|'), b = rest.find('|', a + 1);
      LoadedCheckpoint c = load_checkpoint(rest.substr(0, a));
      run_to(c.world, std::stoll(rest.substr(b + 1)));
      save_checkpoint(rest.substr(a + 1, b - a - 1), c.world, c.protocol_blob);
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "child: %s\n", e.what());
  }
  return 1;
}

[[maybe_unused]] const int child_hook = [] {
  if (const char* spec = std::getenv("BRECCIA_CKPT_CHILD")) std::_Exit(child_main(spec));
  return 0;
}();

pid_t spawn_child(const std::string& spec) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setenv("BRECCIA_CKPT_CHILD", spec.c_str(), 1);
    char* argv[] = {const_cast<char*>("/proc/self/exe"), nullptr};
    ::execv("/proc/self/exe", argv);
    std::_Exit(127);
  }
  return pid;
}

int wait_child(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

/// A small world with every kind of state: contacts with shear history, wall
/// contacts, an intact and a broken bond, a break event, a servo wall.
World rich_world(int polygons, std::int64_t steps) {
  SampleWorldSpec spec;
  spec.polygons = polygons;
  World w = make_sample_world(spec);
  step_world(w, steps);
  set_wall(w, {2, WallMode::stress, 1.0e3});
  step_world(w, 3);
  w.rng.next_u64();  // a non-zero RNG counter
  return w;
}

std::vector<std::uint8_t> small_checkpoint() {
  static const std::vector<std::uint8_t> bytes = encode_checkpoint(rich_world(2, 1700), "proto");
  return bytes;
}

void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}
void put_u64(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v) {
  for (int k = 0; k < 8; ++k) b[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}
/// Recomputes the header checksum after a deliberate header edit.
void reseal_header(std::vector<std::uint8_t>& b) {
  put_u64(b, kCheckpointHeaderSize - 8, xxh3(std::span<const std::uint8_t>(b).first(kCheckpointHeaderSize - 8)));
}

std::string error_of(const std::vector<std::uint8_t>& b) {
  try {
    decode_checkpoint(b);
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("round trip keeps every state array and the protocol blob") {
  const World w = rich_world(30, 1700);
  REQUIRE(w.breaks.size() >= 1);
  REQUIRE(w.bonds.size() == 2);
  REQUIRE((w.bonds.intact(0) != w.bonds.intact(1)));  // one broken, one intact
  REQUIRE(w.contacts.size() > 0);
  REQUIRE(w.wall_contacts.size() > 0);
  bool shear_history = false;
  for (const double f : w.contacts.ft) shear_history |= f != 0.0;
  REQUIRE(shear_history);

  std::string blob = "protocol v1";
  blob.push_back('\0');
  blob += "\xff\x01 binary bytes";
  const auto bytes = encode_checkpoint(w, blob);
  const LoadedCheckpoint c = decode_checkpoint(bytes);
  CHECK(c.protocol_blob == blob);
  CHECK(state_hash(c.world) == state_hash(w));
  CHECK(c.info.state_hash == state_hash(w));
  CHECK(c.info.step == w.step);
  CHECK(c.info.format_version == kCheckpointFormatVersion);
  CHECK(c.info.library_version == BRECCIA_VERSION_STRING);
  CHECK(c.info.file_size() == bytes.size());
  const auto ha = array_hashes(w), hb = array_hashes(c.world);
  REQUIRE(ha.size() == hb.size());
  for (std::size_t k = 0; k < ha.size(); ++k) {
    CAPTURE(ha[k].name);
    CHECK(ha[k].hash == hb[k].hash);
  }
  CHECK(diff_worlds(w, c.world).identical());
  // Fields outside the hash are restored too.
  CHECK(c.world.config.skin == w.config.skin);
  CHECK(c.world.config.threads == w.config.threads);
  CHECK(c.world.config.simd == w.config.simd);
  CHECK(c.world.contacts.i == w.contacts.i);
  CHECK(c.world.contacts.j == w.contacts.j);
  CHECK(c.world.wall_contacts.body == w.wall_contacts.body);
  CHECK(c.world.walls[2].mode == WallMode::stress);
  CHECK(c.world.bodies.world.size() == w.bodies.local.size());

  // Encoding is deterministic: the same state gives the same bytes.
  CHECK(encode_checkpoint(c.world, blob) == bytes);

  // Through a file, and an empty blob.
  const std::string dir = test_dir("roundtrip");
  save_checkpoint(dir + "/a.brc", w);
  const LoadedCheckpoint f = load_checkpoint(dir + "/a.brc");
  CHECK(f.protocol_blob.empty());
  CHECK(state_hash(f.world) == state_hash(w));
  // No temporary file is left behind.
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  CHECK(files == 1);
}

TEST_CASE("an empty world round-trips") {
  World w;
  const LoadedCheckpoint c = decode_checkpoint(encode_checkpoint(w));
  CHECK(state_hash(c.world) == state_hash(w));
  CHECK(c.world.bodies.size() == 0);
}

TEST_CASE("restart in a fresh process reproduces the uninterrupted run") {
  World ref = make_sample_world();
  // The step just after the weak bond breaks.
  std::int64_t after_break = -1;
  while (ref.step < kTotalSteps) {
    apply_schedule(ref);
    step_world(ref);
    if (after_break < 0 && !ref.breaks.empty()) after_break = ref.step + 1;
  }
  REQUIRE(after_break > 0);
  REQUIRE(ref.breaks.size() >= 1);
  const std::uint64_t ref_hash = state_hash(ref);

  const std::string dir = test_dir("restart");
  // Free fall, impact/compaction, just after a bond breaks, at the wall
  // change, mid-"shear", the last step.
  for (const std::int64_t k : {std::int64_t{1}, std::int64_t{777}, std::int64_t{1450}, after_break, kShearStep,
                               std::int64_t{2301}, kTotalSteps - 1}) {
    CAPTURE(k);
    World w = make_sample_world();
    run_to(w, k);
    const std::string in = dir + "/k" + std::to_string(k) + ".brc", out = dir + "/final" + std::to_string(k) + ".brc";
    save_checkpoint(in, w, "blob");
    REQUIRE(wait_child(spawn_child("resume:" + in + "|" + out + "|" + std::to_string(kTotalSteps))) == 0);
    const LoadedCheckpoint fin = load_checkpoint(out);
    CHECK(fin.world.step == kTotalSteps);
    CHECK(state_hash(fin.world) == ref_hash);
    const WorldDiff d = diff_worlds(ref, fin.world);
    CHECK(d.find("breaks.ids")->identical());
    CHECK(d.find("breaks.stresses")->identical());
    if (!d.identical()) MESSAGE(format_diff(d));

    // And in this process, into a fresh World.
    LoadedCheckpoint again = load_checkpoint(in);
    run_to(again.world, kTotalSteps);
    CHECK(state_hash(again.world) == ref_hash);
  }
}

TEST_CASE("every truncation of a checkpoint is rejected with a FileError") {
  const auto full = small_checkpoint();
  MESSAGE("small checkpoint: " << full.size() << " bytes");
  REQUIRE_NOTHROW(decode_checkpoint(full));
  int rejected = 0;
  for (std::size_t n = 0; n < full.size(); ++n) {
    const std::vector<std::uint8_t> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    try {
      decode_checkpoint(cut);
    } catch (const FileError& e) {
      ++rejected;
      // Truncation is reported as such, at an offset inside the file.
      CHECK(std::string(e.what()).find("truncated") != std::string::npos);
      CHECK((e.offset() <= n));
    }
  }
  CHECK(rejected == static_cast<int>(full.size()));
  // Extra bytes after the frame are rejected too.
  auto longer = full;
  longer.push_back(0);
  CHECK_THROWS_AS(decode_checkpoint(longer), FileError);
}

TEST_CASE("random single-bit flips are rejected with a FileError") {
  const auto full = small_checkpoint();
  Rng rng{20240601, 0};
  int rejected = 0;
  const int flips = 600;
  for (int t = 0; t < flips; ++t) {
    auto b = full;
    // Half of the flips in the header, where every field must be covered.
    const std::size_t at = (t % 2 == 0) ? rng.below(kCheckpointHeaderSize) : rng.below(static_cast<std::uint32_t>(b.size()));
    b[at] ^= static_cast<std::uint8_t>(1u << rng.below(8));
    try {
      decode_checkpoint(b);
      FAIL("flip at byte " << at << " was not detected");
    } catch (const FileError& e) {
      ++rejected;
      CHECK(std::strlen(e.what()) > 10);
    }
  }
  CHECK(rejected == flips);
}

TEST_CASE("wrong magic, future version, foreign endianness, other layout, huge sizes") {
  const auto good = small_checkpoint();
  {
    auto b = good;
    b[0] = 'X';
    const std::string e = error_of(b);
    CHECK(e.find("bad magic") != std::string::npos);
    CHECK(e.find("at byte 0") != std::string::npos);
  }
  {
    auto b = good;
    std::memcpy(b.data(), kRecordMagic, 12);
    CHECK(error_of(b).find("run record") != std::string::npos);
  }
  {
    auto b = good;
    put_u32(b, 16, kCheckpointFormatVersion + 1);
    reseal_header(b);
    const std::string e = error_of(b);
    MESSAGE(e);
    CHECK(e.find("version " + std::to_string(kCheckpointFormatVersion + 1)) != std::string::npos);
    CHECK(e.find("reads versions 1 to " + std::to_string(kCheckpointFormatVersion)) != std::string::npos);
    CHECK(e.find("newer") != std::string::npos);
  }
  {
    // The header hash covers the version and the header size: a flipped
    // version byte or a changed size is a damaged header, not a newer
    // format; a sealed header of another size names the version's size.
    auto b = good;
    b[16] ^= 1;
    CHECK(error_of(b).find("checkpoint header checksum mismatch (the header is damaged) (at byte 120)") !=
          std::string::npos);
    CHECK(error_of(b).find("newer") == std::string::npos);
    b = good;
    put_u32(b, 20, kCheckpointHeaderSize + 1);
    CHECK(error_of(b).find("the header is damaged") != std::string::npos);
    reseal_header(b);
    CHECK(error_of(b).find("bad checkpoint header size 129 (format version " +
                           std::to_string(kCheckpointFormatVersion) + " checkpoint headers are 128 bytes)") !=
          std::string::npos);
  }
  {
    auto b = good;
    put_u32(b, 12, kEndianMarkerSwapped);
    reseal_header(b);
    const std::string e = error_of(b);
    CHECK(e.find("big-endian") != std::string::npos);
    CHECK(e.find("at byte 12") != std::string::npos);
  }
  {
    auto b = good;
    put_u64(b, 56, layout_hash() ^ 1);
    reseal_header(b);
    CHECK(error_of(b).find("state layout") != std::string::npos);
  }
  {
    // A hostile but consistent header announcing a huge payload is refused
    // before anything is allocated.
    auto b = good;
    put_u64(b, 64, std::uint64_t{1} << 50);
    reseal_header(b);
    CHECK(error_of(b).find("payload size") != std::string::npos);
  }
  {
    auto b = good;
    put_u64(b, 72, b.size());  // compressed size larger than what follows
    reseal_header(b);
    CHECK(error_of(b).find("truncated") != std::string::npos);
  }
  {
    auto b = good;
    b[kCheckpointHeaderSize + 5] ^= 0x10;  // inside the zstd frame
    CHECK(error_of(b).find("payload checksum") != std::string::npos);
  }
  CHECK_THROWS_AS(decode_checkpoint(std::vector<std::uint8_t>{}), FileError);
  CHECK_THROWS_AS(load_checkpoint("/nonexistent/dir/x.brc"), FileError);
}

TEST_CASE("a failed load leaves the caller's world unchanged") {
  const std::string dir = test_dir("unchanged");
  auto b = small_checkpoint();
  b[b.size() / 2] ^= 1;
  {
    std::FILE* f = std::fopen((dir + "/bad.brc").c_str(), "wb");
    std::fwrite(b.data(), 1, b.size(), f);
    std::fclose(f);
  }
  World w = rich_world(3, 100);
  const std::uint64_t h = state_hash(w);
  try {
    w = load_checkpoint(dir + "/bad.brc").world;
    FAIL("corrupt file loaded");
  } catch (const FileError& e) {
    CHECK(std::string(e.what()).rfind(dir + "/bad.brc: ", 0) == 0);  // names the file
  }
  CHECK(state_hash(w) == h);
}

TEST_CASE("an inconsistent world is refused at save time") {
  World w = rich_world(3, 10);
  w.bodies.material[0] = 99;
  CHECK_THROWS_AS(encode_checkpoint(w), std::invalid_argument);
  CHECK(validate_world(w).find("bodies.material[0]") != std::string::npos);
}

TEST_CASE("kill -9 while writing checkpoints: the file under the real name always loads and resumes") {
  const std::string dir = test_dir("kill9");
  const std::string path = dir + "/loop.brc";
  Rng rng{7, 0};
  // The uninterrupted run, to compare resumed states with.
  World ref = make_sample_world();
  std::vector<std::uint64_t> ref_hash_at(1, state_hash(ref));
  for (int s = 0; s < 4000; ++s) {
    step_world(ref);
    ref_hash_at.push_back(state_hash(ref));
  }
  for (int round = 0; round < 8; ++round) {
    CAPTURE(round);
    fs::remove(path);
    const pid_t pid = spawn_child("loop:" + path);
    REQUIRE(pid > 0);
    // Wait for the first complete checkpoint, then kill at a random moment.
    for (int t = 0; t < 2000 && !fs::exists(path); ++t) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    REQUIRE(fs::exists(path));
    std::this_thread::sleep_for(std::chrono::microseconds(200 + rng.below(150000)));
    ::kill(pid, SIGKILL);
    CHECK(wait_child(pid) == -SIGKILL);
    LoadedCheckpoint c;
    REQUIRE_NOTHROW(c = load_checkpoint(path));
    CHECK(c.protocol_blob == "child-blob step " + std::to_string(c.world.step));
    MESSAGE("killed after step " << c.world.step);
    // It resumes: 30 more steps match the uninterrupted run.
    if (c.world.step + 30 < static_cast<std::int64_t>(ref_hash_at.size())) {
      step_world(c.world, 30);
      CHECK(state_hash(c.world) == ref_hash_at[c.world.step]);
    }
  }
}
