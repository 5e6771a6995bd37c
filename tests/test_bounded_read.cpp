// Every reader reads through InputFile (format/file_io.hpp): only regular
// files, never a blocking open of a fifo, the header checked before the rest
// is read, and every read capped by what the header announces or by an
// absolute limit. Each case is run in a child process under an alarm, so a
// reader that blocks fails here instead of hanging the suite.
#include <doctest/doctest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app/curves_resume.hpp"
#include "app/merge.hpp"
#include "app/plan.hpp"
#include "app/table3.hpp"
#include "format/checkpoint.hpp"
#include "format/record.hpp"
#include "measure/sample.hpp"
#include "sample_world.hpp"
#include "test_dir.hpp"

using namespace breccia;
namespace fs = std::filesystem;

namespace {

constexpr std::uint64_t kSparseBytes = std::uint64_t{2} << 30;  // 2 GiB, no block written

void spit(const std::string& path, const std::vector<std::uint8_t>& b) {
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()),
                                               static_cast<std::streamsize>(b.size()));
}
void spit(const std::string& path, const std::string& s) { std::ofstream(path, std::ios::binary) << s; }

/// `path` made `size` bytes long without writing them (a sparse file).
void extend(const std::string& path, std::uint64_t size) {
  if (!fs::exists(path)) spit(path, std::string());
  fs::resize_file(path, size);
}

struct Outcome {
  bool finished = false;   ///< no signal (the alarm: a blocked read)
  bool refused = false;    ///< threw, naming `names`
  long rss_growth_kb = 0;  ///< peak resident memory above the child's start
  double seconds = 0.0;
};

/// Runs `read` in a child under a 5 s alarm: it must throw an exception whose
/// message holds `names`.
Outcome in_child(const std::function<void()>& read, const std::string& names) {
  int pipefd[2];
  REQUIRE(::pipe(pipefd) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(pipefd[0]);
    ::alarm(5);
    rusage before{};
    ::getrusage(RUSAGE_SELF, &before);
    const auto t0 = std::chrono::steady_clock::now();
    char ok = 0;
    try {
      read();
    } catch (const std::exception& e) {
      ok = std::string(e.what()).find(names) != std::string::npos;
      if (!ok) std::fprintf(stderr, "refused without naming %s: %s\n", names.c_str(), e.what());
    }
    rusage after{};
    ::getrusage(RUSAGE_SELF, &after);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long kb = after.ru_maxrss - before.ru_maxrss;
    (void)!::write(pipefd[1], &ok, 1);
    (void)!::write(pipefd[1], &kb, sizeof kb);
    (void)!::write(pipefd[1], &s, sizeof s);
    ::_exit(0);
  }
  ::close(pipefd[1]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  Outcome o;
  o.finished = WIFEXITED(status);
  char ok = 0;
  if (o.finished && ::read(pipefd[0], &ok, 1) == 1 &&
      ::read(pipefd[0], &o.rss_growth_kb, sizeof o.rss_growth_kb) == sizeof o.rss_growth_kb &&
      ::read(pipefd[0], &o.seconds, sizeof o.seconds) == sizeof o.seconds)
    o.refused = ok != 0;
  ::close(pipefd[0]);
  return o;
}

/// Refused, at once, in little memory.
void check_refused(const char* what, const std::function<void()>& read, const std::string& names) {
  INFO(what);
  const Outcome o = in_child(read, names);
  REQUIRE_MESSAGE(o.finished, "blocked (killed by the alarm) or crashed");
  CHECK(o.refused);
  CHECK(o.seconds < 1.0);
  CHECK(o.rss_growth_kb < 32 * 1024);
}

std::string fifo_at(const std::string& path) {
  fs::remove(path);
  REQUIRE(::mkfifo(path.c_str(), 0600) == 0);
  return path;
}

}  // namespace

TEST_CASE("only regular files are read: a fifo, a directory, a device, a dangling link are refused unopened") {
  const std::string d = fresh_test_dir("bounded_read", "kinds");
  const std::string fifo = fifo_at(d + "/fifo");
  fs::create_symlink(d + "/none", d + "/dangling");
  fs::create_symlink(fifo, d + "/to_fifo");
  check_refused("fifo", [&] { InputFile f(fifo); }, fifo + ": is a fifo, not a regular file");
  check_refused("link to a fifo", [&] { InputFile f(d + "/to_fifo"); }, "is a fifo, not a regular file");
  check_refused("directory", [&] { InputFile f(d); }, d + ": is a directory, not a regular file");
  check_refused("/dev/zero", [&] { InputFile f("/dev/zero"); }, "/dev/zero: is a character device");
  check_refused("dangling link", [&] { InputFile f(d + "/dangling"); }, d + "/dangling: cannot open");
  // Each reader of the application, given a fifo where its file should be.
  check_refused("checkpoint", [&] { load_checkpoint(fifo); }, "is a fifo");
  check_refused("record", [&] { RecordReader r(fifo); }, "is a fifo");
  check_refused("any state", [&] { load_any_state(fifo); }, "is a fifo");
  check_refused("test spec", [&] { read_test_spec(fifo); }, fifo);
  check_refused("summary", [&] { read_summary(fifo); }, fifo);
  check_refused("curves", [&] { truncate_curves(fifo, 10); }, fifo);
  fifo_at(d + "/plan.json");
  check_refused("plan", [&] { read_plan(d); }, d + "/plan.json: is a fifo");
  fifo_at(d + "/table3.csv");
  check_refused("table3", [&] { read_table3(d); }, d + "/table3.csv: is a fifo");
}

TEST_CASE("a 2 GiB sparse file is refused after its first bytes, in little memory") {
  const std::string d = fresh_test_dir("bounded_read", "sparse");
  const std::string zeros = d + "/zeros";
  extend(zeros, kSparseBytes);
  check_refused("checkpoint", [&] { load_checkpoint(zeros); }, zeros + ": bad magic");
  check_refused("record", [&] { RecordReader r(zeros); }, zeros + ": bad magic");
  check_refused("any state", [&] { load_any_state(zeros); }, zeros + ": bad magic");
  check_refused("spec", [&] { read_test_spec(zeros); }, "exceeds the limit");
  check_refused("summary", [&] { read_summary(zeros); }, "exceeds the limit");

  // A valid header, then 2 GiB: the size the header announces is what is read.
  const std::vector<std::uint8_t> ck = encode_checkpoint(make_sample_world({.polygons = 2}));
  spit(d + "/ck.brc", ck);
  extend(d + "/ck.brc", kSparseBytes);
  check_refused("checkpoint + zeros", [&] { load_checkpoint(d + "/ck.brc"); }, "unexpected bytes after the payload");
  {
    World w = make_sample_world({.polygons = 2});
    RecordWriter rec(d + "/rec.brr", w, 10, 0);
    rec.close(w);
  }
  extend(d + "/rec.brr", kSparseBytes);
  const Outcome o = in_child(
      [&] {
        const RecordReader r(d + "/rec.brr");
        // Read up to the end chunk; the zeros after it are not read.
        throw std::runtime_error(r.complete() ? r.tail_error() : "not complete");
      },
      "bytes after the end chunk");
  CHECK(o.finished);
  CHECK(o.refused);
  CHECK(o.rss_growth_kb < 32 * 1024);

  // curves.csv: its header, then 2 GiB without a newline.
  spit(d + "/curves.csv", sample_csv_header() + "\n");
  extend(d + "/curves.csv", kSparseBytes);
  check_refused("curves", [&] { truncate_curves(d + "/curves.csv", 10); }, "a row of more than");
  // table3.csv over its cap.
  extend(d + "/table3.csv", kMaxTableBytes + 1);
  check_refused("table3", [&] { read_table3(d); }, "exceeds the limit of");
  fs::remove_all(d);  // no 2 GiB files (sparse as they are) left in the build folder
}
