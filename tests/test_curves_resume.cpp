// curves.csv cut back to a checkpoint's step when a killed test is resumed:
// the rows before the step kept byte for byte, and a last row that a kill cut
// inside its step number ("1" of "1000,...", which reads as step 1) dropped
// rather than kept. Bad files throw and leave the file as it was.
#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include "app/curves_resume.hpp"
#include "format/file_io.hpp"
#include "measure/sample.hpp"
#include "test_dir.hpp"

using namespace breccia;

namespace {

std::string row(long step) {
  const std::string h = sample_csv_header();
  std::string r = std::to_string(step);
  for (auto i = std::count(h.begin(), h.end(), ','); i > 0; --i) r += ",0.25";
  return r + "\n";
}

// Header and rows at steps 0, 100, ..., 100*(n-1), then `tail`.
std::string curves(int n, const std::string& tail = "") {
  std::string s = sample_csv_header() + "\n";
  for (int k = 0; k < n; ++k) s += row(100L * k);
  return s + tail;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = fresh_test_dir("curves_resume", name.c_str()) + "/curves.csv";
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string slurp(const std::string& path) {
  const auto b = read_file(path, std::uint64_t{1} << 30);
  return {b.begin(), b.end()};
}

}  // namespace

TEST_CASE("the rows before the checkpoint's step are kept, the row at it and after dropped") {
  const auto p = write("cut", curves(10));
  truncate_curves(p, 500);
  CHECK(slurp(p) == curves(5));
  truncate_curves(p, 10'000);  // nothing at or past it: unchanged
  CHECK(slurp(p) == curves(5));
}

TEST_CASE("a last row cut by a kill is dropped, even one cut inside its step number") {
  // "1" is what is left of the row of step 1000: read as a number it is step
  // 1, below the checkpoint's step, and keeping it corrupts the file.
  for (const std::string& tail : {std::string("1"), row(1000).substr(0, 9), std::string("10")}) {
    const auto p = write("kill", curves(10, tail));
    truncate_curves(p, 1000);
    CHECK(slurp(p) == curves(10));
  }
}

TEST_CASE("a file that cannot be continued throws naming it and is left as it was") {
  const std::string bad_rows[] = {
      curves(3) + "250,1,2\n",                       // a complete row with too few fields
      curves(3) + row(100),                          // steps not increasing
      curves(3) + "x" + row(300).substr(3),          // a step that is not a number
      "step,time_s\n" + row(0).substr(0, 2) + "\n",  // another version's header
  };
  for (const auto& text : bad_rows) {
    const auto p = write("bad", text);
    CHECK_THROWS_WITH(truncate_curves(p, 1000), doctest::Contains(p.c_str()));
    CHECK(slurp(p) == text);
  }
  CHECK_THROWS_WITH(truncate_curves(fresh_test_dir("curves_resume", "none") + "/curves.csv", 100),
                    doctest::Contains("missing"));
}
