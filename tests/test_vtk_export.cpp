// VTK export (lib/app/export_vtk): per-body stress against hand-derived values,
// and the structure of the .vtp / .pvd documents. The files are read back with
// VTK's own reader by tests/plot.cmake (python3-vtk9).
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bond_scene.hpp"
#include "format/checkpoint.hpp"
#include "app/export_vtk.hpp"

using namespace breccia;
namespace fs = std::filesystem;

namespace {

/// Three unit-thickness squares of side s in a row (centroids at -s, 0, +s),
/// not bonded, pressed together by two contacts of normal force F each.
World row_of_three(double s, double F) {
  World w;
  const auto m = add_material(w, Material{});
  for (int k = -1; k <= 1; ++k) {
    const double cx = k * s;
    add_polygon_body(w, test::box(cx - 0.5 * s, -0.5 * s, cx + 0.5 * s, 0.5 * s), m);
  }
  w.contacts.resize(2);
  for (int k = 0; k < 2; ++k) {
    w.contacts.i[k] = k;
    w.contacts.j[k] = k + 1;
    w.contacts.key[k] = pair_key(k, k + 1);
    w.contacts.fn[k] = F;  // on j, along n = +x (from i to j)
    w.contacts.ft[k] = 0.0;
    w.contacts.nx[k] = 1.0;
    w.contacts.ny[k] = 0.0;
    w.contacts.px[k] = (k - 0.5) * s;  // the shared faces, x = -s/2 and +s/2
    w.contacts.py[k] = 0.0;
    w.contacts.depth[k] = 1e-4;
    w.contacts.area[k] = 1e-6;
  }
  return w;
}

int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("body stress of a square squeezed by two opposite contacts is F / side, compression positive") {
  const double s = 0.2, F = 3.0e4;
  const World w = row_of_three(s, F);
  const auto st = body_stresses(w);
  REQUIRE(st.size() == 3);
  // Middle body: -(1/A) [(+F)(-s/2) + (-F)(+s/2)] = F s / s^2 = F / s.
  CHECK(st[1].xx == doctest::Approx(F / s).epsilon(1e-12));
  CHECK(st[1].yy == doctest::Approx(0.0));
  CHECK(st[1].xy == doctest::Approx(0.0));
  // End bodies carry one contact each: half the lever sum, F / (2 s).
  CHECK(st[0].xx == doctest::Approx(F / (2 * s)).epsilon(1e-12));
  CHECK(st[2].xx == doctest::Approx(F / (2 * s)).epsilon(1e-12));
}

TEST_CASE("body stress from a stretched bond is tensile (negative) and symmetric") {
  auto bar = test::bonded_bar(BondStrength{});
  const double d = 1e-6;
  bar.w.bodies.x[1] += d;  // opens the bond: Fn = kn d, tension
  const auto st = body_stresses(bar.w);
  // Body 0 is pulled toward +x at the bond point, the midpoint of the anchor
  // copies (x = d/2, so (s + d)/2 from its centroid): sigma_xx =
  // -(kn d)(s + d) / (2 s^2); body 1 the same by symmetry.
  const double expect = -bar.kn * d * (bar.s + d) / (2 * bar.s * bar.s);
  CHECK(st[0].xx == doctest::Approx(expect).epsilon(1e-12));
  CHECK(st[1].xx == doctest::Approx(expect).epsilon(1e-12));
  CHECK(st[0].xy == doctest::Approx(st[0].yx));
}

TEST_CASE("vtp documents: one polygon per body, one line per contact and per bond, as declared") {
  const World w = row_of_three(0.1, 1.0);
  const std::string b = vtp_bodies(w);
  CHECK(b.find("NumberOfPoints=\"12\"") != std::string::npos);
  CHECK(b.find("NumberOfPolys=\"3\"") != std::string::npos);
  CHECK(b.find("Name=\"stress\" NumberOfComponents=\"9\"") != std::string::npos);
  CHECK(b.find("Name=\"TimeValue\"") != std::string::npos);
  const std::string c = vtp_contacts(w);
  CHECK(c.find("NumberOfPoints=\"4\"") != std::string::npos);
  CHECK(c.find("NumberOfLines=\"2\"") != std::string::npos);
  auto bar = test::bonded_bar(BondStrength{});
  bar.w.bonds.mode[0] = static_cast<std::uint8_t>(BreakMode::shear);
  const std::string d = vtp_bonds(bar.w);
  CHECK(d.find("NumberOfLines=\"1\"") != std::string::npos);
  CHECK(d.find("Name=\"mode\" format=\"ascii\">\n          3\n") != std::string::npos);
  CHECK(d.find("Name=\"intact\" format=\"ascii\">\n          0\n") != std::string::npos);
  // Every DataArray is closed and the document ends properly.
  CHECK(count(b, "<DataArray") == count(b, "</DataArray>"));
  CHECK(b.rfind("</VTKFile>\n") == b.size() - 11);
}

TEST_CASE("export_vtk_series: parent-folder stems for equal names, a .pvd in time order") {
  const fs::path root = fs::temp_directory_path() / "breccia-test-vtk";
  fs::remove_all(root);
  fs::create_directories(root / "B_1MPa");
  fs::create_directories(root / "A_1MPa");
  World late = row_of_three(0.1, 1.0), early = row_of_three(0.1, 2.0);
  late.time = 2.0;
  late.step = 20;
  early.time = 1.0;
  early.step = 10;
  save_checkpoint((root / "B_1MPa" / "final.brc").string(), late);
  save_checkpoint((root / "A_1MPa" / "final.brc").string(), early);
  const auto out = export_vtk_series(
      {(root / "B_1MPa" / "final.brc").string(), (root / "A_1MPa" / "final.brc").string()}, (root / "vtk").string());
  REQUIRE(out.size() == 2);
  CHECK(fs::path(out[0].bodies).filename() == "A_1MPa_final_bodies.vtp");  // earlier first
  CHECK(fs::path(out[1].bonds).filename() == "B_1MPa_final_bonds.vtp");
  CHECK(out[0].n_bodies == 3);
  CHECK(out[0].n_contacts == 2);
  const std::string pvd = slurp((root / "vtk" / "series.pvd").string());
  CHECK(count(pvd, "<DataSet ") == 10);  // 2 states x 5 parts (bodies, contacts, bonds, walls, centroids)
  CHECK(pvd.find("timestep=\"1\" group=\"\" part=\"0\" file=\"A_1MPa_final_bodies.vtp\"") < pvd.find("B_1MPa"));
  for (const auto& f : out) {
    CHECK(fs::is_regular_file(f.contacts));
    CHECK(fs::is_regular_file(f.walls));
    CHECK(fs::is_regular_file(f.centroids));
  }
  fs::remove_all(root);
}
