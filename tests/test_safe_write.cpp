// Every writer (checkpoint, record, CSV, JSON/Markdown tables, VTK) writes to
// the regular file a path names: a device node, fifo or directory is refused
// and left as it was, a symlink is written through, a failed write (a full
// disk, simulated with RLIMIT_FSIZE) leaves the old file and no temporary, and
// a temporary left by a killed process is removed by the next save.
#include <doctest/doctest.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app/campaign.hpp"
#include "format/checkpoint.hpp"
#include "app/export_csv.hpp"
#include "app/export_vtk.hpp"
#include "format/file_io.hpp"
#include "format/record.hpp"
#include "format/safe_write.hpp"
#include "format/state_hash.hpp"
#include "app/table3.hpp"
#include "scene.hpp"

using namespace breccia;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path p;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "breccia-safe-XXXXXX").string();
    REQUIRE(mkdtemp(t.data()) != nullptr);
    p = t;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(p, ec);
  }
  std::string operator/(const std::string& n) const { return (p / n).string(); }
};

mode_t kind(const std::string& path) {
  struct stat st {};
  REQUIRE(::lstat(path.c_str(), &st) == 0);
  return st.st_mode & S_IFMT;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// A character device like /dev/full (1, 7) when we may create one (root),
/// otherwise a fifo: both must survive every writer unchanged.
mode_t make_special(const std::string& path) {
  if (::mknod(path.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0) return S_IFCHR;
  REQUIRE(::mkfifo(path.c_str(), 0666) == 0);
  return S_IFIFO;
}

World small_world() { return test::pile(4, 3); }

using Writer = std::function<void(const std::string& path)>;

std::vector<std::pair<const char*, Writer>> writers() {
  static const World w = small_world();
  return {
      {"checkpoint", [](const std::string& p) { save_checkpoint(p, w); }},
      {"record", [](const std::string& p) { RecordWriter r(p, w, 10, 0); r.close(w); }},
      {"text (JSON, Markdown)", [](const std::string& p) { write_text_atomic(p, "{\"a\": 1}\n"); }},
  };
}

}  // namespace

TEST_CASE("a device node, a fifo or a directory at the path is refused and left as it was") {
  for (const auto& [name, write] : writers()) {
    CAPTURE(name);
    TempDir d;
    const mode_t m = make_special(d / "node");
    CHECK_THROWS_WITH_AS(write(d / "node"), doctest::Contains("not a regular file"), FileError);
    CHECK(kind(d / "node") == m);
    fs::create_directory(d / "dir");
    CHECK_THROWS_AS(write(d / "dir"), FileError);
    CHECK(kind(d / "dir") == S_IFDIR);
    // Through a symlink too: the link and the node both stay.
    fs::create_symlink(d / "node", d / "link");
    CHECK_THROWS_AS(write(d / "link"), FileError);
    CHECK(kind(d / "link") == S_IFLNK);
    CHECK(kind(d / "node") == m);
    // Nothing else was left in the folder.
    CHECK(std::distance(fs::directory_iterator(d.p), fs::directory_iterator()) == 3);
  }
}

TEST_CASE("a symlink to a regular file is written through, and stays a symlink") {
  const World w = small_world();
  TempDir d;
  fs::create_directory(d / "real");
  { std::ofstream(d / "real/target.brc") << "old"; }
  ::chmod((d / "real/target.brc").c_str(), 0640);
  fs::create_symlink("real/target.brc", d / "link.brc");  // relative link
  save_checkpoint(d / "link.brc", w);
  CHECK(kind(d / "link.brc") == S_IFLNK);
  CHECK(kind(d / "real/target.brc") == S_IFREG);
  CHECK(load_checkpoint(d / "real/target.brc").info.state_hash == state_hash(w));
  struct stat st {};
  ::stat((d / "real/target.brc").c_str(), &st);
  CHECK((st.st_mode & 0777) == 0640);  // the replaced file keeps its permissions
  // A dangling link names the file to create.
  fs::create_symlink("made.csv", d / "dangling.csv");
  write_text_atomic(d / "dangling.csv", "a,b\n");
  CHECK(kind(d / "dangling.csv") == S_IFLNK);
  CHECK(slurp(d / "made.csv") == "a,b\n");
  // The record streams through the link as well.
  fs::create_symlink("real/rec.brr", d / "rec.brr");
  { RecordWriter r(d / "rec.brr", w, 10, 0); r.close(w); }
  CHECK(kind(d / "rec.brr") == S_IFLNK);
  CHECK(RecordReader(d / "real/rec.brr").complete());
}

TEST_CASE("the folder writers refuse a special file among their outputs") {
  const World w = small_world();
  TempDir d;
  const mode_t m = make_special(d / "bodies.csv");
  CHECK_THROWS_AS(export_csv(w, d.p.string()), FileError);
  CHECK(kind(d / "bodies.csv") == m);
  const mode_t m2 = make_special(d / "s_bodies.vtp");
  CHECK_THROWS_AS(export_vtk(w, d.p.string(), "s"), FileError);
  CHECK(kind(d / "s_bodies.vtp") == m2);
  const mode_t m3 = make_special(d / "table3.csv");
  CHECK_THROWS_AS(write_table3({}, d.p.string()), FileError);
  CHECK(kind(d / "table3.csv") == m3);
}

namespace {

/// Runs `f` in a child process whose files may not grow past `limit` bytes
/// (writes beyond fail with EFBIG, as they would with ENOSPC on a full disk).
/// Returns the child's exit status: 0 when f threw FileError, 1 when it did
/// not throw, 2 for anything else.
int with_file_size_limit(rlim_t limit, const std::function<void()>& f) {
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit rl{limit, limit};
    if (::setrlimit(RLIMIT_FSIZE, &rl) != 0) _exit(3);
    try {
      f();
    } catch (const FileError& e) {
      std::fprintf(stderr, "expected: %s\n", e.what());
      _exit(0);
    } catch (...) {
      _exit(2);
    }
    _exit(1);
  }
  int st = 0;
  REQUIRE(waitpid(pid, &st, 0) == pid);
  REQUIRE(WIFEXITED(st));
  return WEXITSTATUS(st);
}

}  // namespace

TEST_CASE("a write that fails (full disk) throws, keeps the old file and leaves no temporary") {
  const World w = test::pile(40, 5);
  REQUIRE(encode_checkpoint(w).size() > 4096);  // larger than the limit below
  TempDir d;
  { std::ofstream(d / "old.brc") << "old contents"; }
  CHECK(with_file_size_limit(4096, [&] { save_checkpoint(d / "old.brc", w); }) == 0);
  CHECK(slurp(d / "old.brc") == "old contents");
  CHECK(with_file_size_limit(4096, [&] { write_text_atomic(d / "summary.json", std::string(10000, 'x')); }) == 0);
  CHECK_FALSE(fs::exists(d / "summary.json"));
  CHECK(with_file_size_limit(1024, [&] { export_csv(w, d / "csv"); }) == 0);  // bodies.csv: 3 KB
  // The record is a journal (readable up to its last complete chunk): its
  // failure is reported, and what it holds is never a complete record.
  CHECK(with_file_size_limit(4096, [&] { RecordWriter r(d / "rec.brr", w, 1, 0); r.close(w); }) == 0);
  if (fs::exists(d / "rec.brr")) CHECK_FALSE(RecordReader(d / "rec.brr").complete());
  // Only the files we made, and none of the temporaries.
  for (const auto& e : fs::recursive_directory_iterator(d.p))
    CHECK_MESSAGE(e.path().filename().string().find(".tmp.") == std::string::npos, e.path().string());
  // With room to write, the same calls succeed.
  CHECK(with_file_size_limit(RLIM_INFINITY, [&] {
          save_checkpoint(d / "old.brc", w);
          throw FileError("done");
        }) == 0);
  CHECK(load_checkpoint(d / "old.brc").info.state_hash == state_hash(w));
}

TEST_CASE("a temporary left by a killed writer is removed by the next save beside it") {
  const World w = small_world();
  TempDir d;
  // The pid of a process that no longer exists.
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  const std::string stale = d / ("checkpoint.brc.tmp." + std::to_string(dead));
  const std::string live = d / ("checkpoint.brc.tmp." + std::to_string(getppid()));  // a live process
  { std::ofstream(stale) << "half"; }
  { std::ofstream(live) << "in progress"; }
  { std::ofstream(d / "other.brc.tmp.1x") << "not ours"; }
  save_checkpoint(d / "checkpoint.brc", w);
  CHECK_FALSE(fs::exists(stale));
  CHECK(fs::exists(live));
  CHECK(fs::exists(d / "other.brc.tmp.1x"));
  CHECK(load_checkpoint(d / "checkpoint.brc").info.state_hash == state_hash(w));
}
