// The acceptance rows of table3_comparison.md, on constructed campaigns whose
// answers are known: series A at the paper's angles less a common offset, and
// the same with one angle moved, one peak late and one sample contracting.
#include <doctest/doctest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "app/table3.hpp"
#include "test_dir.hpp"

using namespace breccia;

namespace {

struct ARow {
  double s3, phi, strain, vol;
};

void write_campaign(const std::string& dir, const ARow (&rows)[4]) {
  std::ofstream f(dir + "/table3.csv");
  f << "series,sigma3_mpa,phi_peak_deg,axial_strain_at_peak,bonds_broken_pct,volumetric_strain_final,state_hash\n";
  for (const auto& r : rows) f << "A," << r.s3 << "," << r.phi << "," << r.strain << ",0," << r.vol << ",0\n";
}

// Whether the findings row that starts with `what` says held (true) or not held.
bool held(const std::string& md, const std::string& what) {
  std::istringstream in(md);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("| " + what, 0) == 0) return line.find("| **held** |") != std::string::npos;
  FAIL("no row '" << what << "' in table3_comparison.md");
  return false;
}

std::string comparison(const char* name, const ARow (&rows)[4]) {
  const std::string dir = fresh_test_dir("table3_findings", name);
  write_campaign(dir, rows);
  write_table3_comparison(dir, {dir}, dir);
  std::ifstream f(dir + "/table3_comparison.md");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

const char* kLevel = "A at 1 and 2 MPa within 1.5 deg";
const char* kPeak = "A peaks by 5 % axial strain";
const char* kDilates = "A dilates at 0.5 and 1 MPa";
const char* kFall = "A: phi falls by 4.2";

}  // namespace

TEST_CASE("series A 1.8 deg under the paper everywhere: every A criterion holds") {
  // Paper: 37.6, 36.2, 34.8, 33.4 deg. An offset of -1.8 is inside the 2 deg allowed.
  const ARow rows[4] = {{0.5, 35.8, 0.04, -0.05}, {1, 34.4, 0.06, -0.04}, {2, 33.0, 0.08, -0.02}, {4, 31.6, 0.10, 0.01}};
  const std::string md = comparison("level", rows);
  CHECK(held(md, kLevel));
  CHECK(held(md, kPeak));
  CHECK(held(md, kDilates));
  CHECK(held(md, kFall));  // 35.8 - 31.6 = 4.2
}

TEST_CASE("an offset over 2 deg, a late peak, a contracting sample: each criterion fails on its own") {
  // Offset -2.5: the level criterion fails although the shape is the paper's.
  const ARow shifted[4] = {{0.5, 35.1, 0.04, -0.05}, {1, 33.7, 0.06, -0.04}, {2, 32.3, 0.08, -0.02}, {4, 30.9, 0.10, 0.01}};
  CHECK_FALSE(held(comparison("offset", shifted), kLevel));
  // 1 MPa 2.25 deg above the common offset (-0.25): not within 1.5.
  const ARow bent[4] = {{0.5, 36.6, 0.04, -0.05}, {1, 38.2, 0.06, -0.04}, {2, 33.8, 0.08, -0.02}, {4, 32.4, 0.10, 0.01}};
  CHECK_FALSE(held(comparison("bent", bent), kLevel));
  // Peak at 6 % at 0.5 MPa, and peaks that do not move later with sigma_3.
  const ARow late[4] = {{0.5, 35.8, 0.06, -0.05}, {1, 34.4, 0.07, -0.04}, {2, 33.0, 0.08, -0.02}, {4, 31.6, 0.10, 0.01}};
  CHECK_FALSE(held(comparison("late", late), kPeak));
  const ARow flat[4] = {{0.5, 35.8, 0.04, -0.05}, {1, 34.4, 0.08, -0.04}, {2, 33.0, 0.07, -0.02}, {4, 31.6, 0.10, 0.01}};
  CHECK_FALSE(held(comparison("flat", flat), kPeak));
  // Contraction at 1 MPa.
  const ARow dense[4] = {{0.5, 35.8, 0.04, -0.05}, {1, 34.4, 0.06, 0.004}, {2, 33.0, 0.08, -0.02}, {4, 31.6, 0.10, 0.01}};
  CHECK_FALSE(held(comparison("dense", dense), kDilates));
  CHECK(held(comparison("dense2", dense), kLevel));  // the others still hold
}
