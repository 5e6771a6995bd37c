#include "app/export_vtk.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <numeric>
#include <numbers>
#include <set>
#include <system_error>

#include "force/bond_law.hpp"
#include "format/checkpoint.hpp"
#include "format/file_io.hpp"
#include "format/record.hpp"
#include "measure/sample.hpp"
#include "step/contact_depth.hpp"

namespace breccia {

namespace fs = std::filesystem;

namespace {

// ---- a tiny VTK XML writer (ASCII DataArrays) --------------------------------

void put(std::string& s, double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, std::isfinite(v) ? v : 0.0);
  s.append(b, r.ptr);
}
void put(std::string& s, std::int64_t v) { s += std::to_string(v); }

/// A DataArray element; `values` holds n tuples of `comps` components.
template <class T>
void data_array(std::string& s, const char* type, const char* name, int comps, const std::vector<T>& values) {
  s += "        <DataArray type=\"";
  s += type;
  s += '"';
  if (name) {
    s += " Name=\"";
    s += name;
    s += '"';
  }
  if (comps != 1) s += " NumberOfComponents=\"" + std::to_string(comps) + '"';
  s += " format=\"ascii\">\n";
  for (std::size_t k = 0; k < values.size(); ++k) {
    s += (k % static_cast<std::size_t>(std::max(comps, 6)) == 0) ? (k ? "\n          " : "          ") : " ";
    if constexpr (std::is_floating_point_v<T>)
      put(s, static_cast<double>(values[k]));
    else
      put(s, static_cast<std::int64_t>(values[k]));
  }
  s += "\n        </DataArray>\n";
}

struct Doc {
  std::string s;
  Doc(double time, std::int64_t step, std::size_t points, std::size_t lines, std::size_t polys,
      std::size_t verts = 0) {
    s = "<?xml version=\"1.0\"?>\n"
        "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        "  <PolyData>\n"
        "    <FieldData>\n";
    // TimeValue is the name ParaView reads the time of a dataset from.
    s += "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">";
    put(s, time);
    s += "</DataArray>\n      <DataArray type=\"Int64\" Name=\"step\" NumberOfTuples=\"1\" format=\"ascii\">";
    put(s, step);
    s += "</DataArray>\n    </FieldData>\n";
    s += "    <Piece NumberOfPoints=\"" + std::to_string(points) + "\" NumberOfVerts=\"" + std::to_string(verts) + "\" NumberOfLines=\"" +
         std::to_string(lines) + "\" NumberOfStrips=\"0\" NumberOfPolys=\"" + std::to_string(polys) + "\">\n";
  }
  void points(const std::vector<double>& xyz) {
    s += "      <Points>\n";
    data_array(s, "Float64", "Points", 3, xyz);
    s += "      </Points>\n";
  }
  void begin(const char* what) { s += std::string("      <") + what + ">\n"; }
  void end(const char* what) { s += std::string("      </") + what + ">\n"; }
  /// Cells of consecutive point runs: sizes[k] points for cell k.
  void cells(const char* what, const std::vector<std::int64_t>& sizes) {
    std::vector<std::int64_t> conn, off;
    std::int64_t p = 0;
    for (const auto n : sizes) {
      for (std::int64_t q = 0; q < n; ++q) conn.push_back(p++);
      off.push_back(p);
    }
    begin(what);
    data_array(s, "Int64", "connectivity", 1, conn);
    data_array(s, "Int64", "offsets", 1, off);
    end(what);
  }
  std::string finish() {
    s += "    </Piece>\n  </PolyData>\n</VTKFile>\n";
    return std::move(s);
  }
};

void xyz(std::vector<double>& v, Vec2 p) {
  v.push_back(p.x);
  v.push_back(p.y);
  v.push_back(0.0);
}
void tensor9(std::vector<double>& v, const Tensor2& t) {
  const double a[9] = {t.xx, t.xy, 0.0, t.yx, t.yy, 0.0, 0.0, 0.0, 0.0};
  v.insert(v.end(), a, a + 9);
}

Vec2 centroid(const Bodies& b, std::size_t i) { return {b.x[i], b.y[i]}; }

void write_text(const std::string& path, const std::string& text) {
  write_file_atomic(path, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()),
                                                        text.size()));
}

/// Base particles with at least one broken bond.
std::vector<std::uint8_t> broken_bases(const World& w) {
  int n_base = 0;
  for (const auto b : w.bodies.base) n_base = std::max(n_base, b + 1);
  std::vector<std::uint8_t> broken(static_cast<std::size_t>(n_base), 0);
  for (std::size_t k = 0; k < w.bonds.size(); ++k)
    if (!w.bonds.intact(k) && w.bonds.base[k] >= 0 && w.bonds.base[k] < n_base) broken[w.bonds.base[k]] = 1;
  return broken;
}

std::string xml_escape(const std::string& in) {
  std::string o;
  for (const char ch : in) {
    switch (ch) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += ch;
    }
  }
  return o;
}

}  // namespace

std::vector<Tensor2> body_stresses(const World& w) {
  const Bodies& b = w.bodies;
  std::vector<Tensor2> s(b.size());
  auto add = [&](std::size_t body, Vec2 f_on_body, Vec2 p) {
    const Vec2 r = p - centroid(b, body);
    Tensor2& t = s[body];
    t.xx -= f_on_body.x * r.x;
    t.xy -= f_on_body.x * r.y;
    t.yx -= f_on_body.y * r.x;
    t.yy -= f_on_body.y * r.y;
  };
  const Contacts& c = w.contacts;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec2 n{c.nx[k], c.ny[k]};
    const Vec2 f = c.fn[k] * n + c.ft[k] * perp(n);  // on j
    const Vec2 p{c.px[k], c.py[k]};
    add(static_cast<std::size_t>(c.j[k]), f, p);
    add(static_cast<std::size_t>(c.i[k]), -f, p);
  }
  const Bonds& d = w.bonds;
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (!d.intact(k)) continue;
    const std::int32_t i = d.i[k], j = d.j[k];
    const Rot qi{b.qc[i], b.qs[i]}, qj{b.qc[j], b.qs[j]};
    const Vec2 mi = centroid(b, i) + rotate(qi, {d.aix[k], d.aiy[k]});
    const Vec2 mj = centroid(b, j) + rotate(qj, {d.ajx[k], d.ajy[k]});
    const BondForce f = bond_force(mi, mj, rotate(qi, {d.nix[k], d.niy[k]}), rotate(qj, {d.njx[k], d.njy[k]}),
                                   (b.theta[j] - b.theta[i]) - d.theta0[k], d.kn[k], d.ks[k], d.kr[k]);
    add(static_cast<std::size_t>(i), f.force_on_i, f.point);
    add(static_cast<std::size_t>(j), -f.force_on_i, f.point);
  }
  const WallContacts& wc = w.wall_contacts;
  for (std::size_t k = 0; k < wc.size(); ++k) {
    const Vec2 n{wc.nx[k], wc.ny[k]};
    add(static_cast<std::size_t>(wc.body[k]), wc.fn[k] * n + wc.ft[k] * perp(n), Vec2{wc.px[k], wc.py[k]});
  }
  for (std::size_t i = 0; i < b.size(); ++i) {
    Tensor2& t = s[i];
    const double inv = b.area[i] > 0.0 ? 1.0 / b.area[i] : 0.0;
    t = symmetric_part(Tensor2{t.xx * inv, t.xy * inv, t.yx * inv, t.yy * inv});
  }
  return s;
}

std::string vtp_bodies(const World& w) {
  const Bodies& b = w.bodies;
  const std::size_t n = b.size();
  std::vector<double> pts;
  std::vector<std::int64_t> sizes;
  pts.reserve(3 * b.vertex_count());
  for (std::size_t i = 0; i < n; ++i) {
    const Rot q{b.qc[i], b.qs[i]};
    const auto v0 = static_cast<std::size_t>(b.vbegin[i]);
    const auto nv = static_cast<std::size_t>(b.vcount[i]);
    for (std::size_t v = v0; v < v0 + nv; ++v) xyz(pts, centroid(b, i) + rotate(q, b.local[v]));
    sizes.push_back(static_cast<std::int64_t>(nv));
  }
  const Fragments fr = world_fragments(w);
  const auto stress = body_stresses(w);
  const auto broken = broken_bases(w);
  std::vector<std::int32_t> id(n), frag(fr.label.begin(), fr.label.end());
  std::iota(id.begin(), id.end(), 0);
  std::vector<std::uint8_t> bb(n);
  std::vector<double> vel, sig, pmean, pdev;
  for (std::size_t i = 0; i < n; ++i) {
    const auto base = b.base[i];
    bb[i] = (base >= 0 && static_cast<std::size_t>(base) < broken.size()) ? broken[base] : 0;
    xyz(vel, {b.vx[i], b.vy[i]});
    tensor9(sig, stress[i]);
    const Principal p = principal(stress[i]);
    pmean.push_back(0.5 * (p.s1 + p.s3));
    pdev.push_back(0.5 * (p.s1 - p.s3));
  }
  Doc d(w.time, w.step, pts.size() / 3, 0, n);
  d.points(pts);
  d.s += "      <CellData Scalars=\"base\" Vectors=\"velocity\" Tensors=\"stress\">\n";
  data_array(d.s, "Int32", "body_id", 1, id);
  data_array(d.s, "Int32", "base", 1, b.base);
  data_array(d.s, "Int32", "fragment", 1, frag);
  data_array(d.s, "Int32", "material", 1, b.material);
  data_array(d.s, "UInt8", "base_broken", 1, bb);
  data_array(d.s, "Float64", "area", 1, b.area);
  data_array(d.s, "Float64", "velocity", 3, vel);
  data_array(d.s, "Float64", "angular_velocity", 1, b.w);
  data_array(d.s, "Float64", "stress", 9, sig);
  data_array(d.s, "Float64", "mean_stress", 1, pmean);
  data_array(d.s, "Float64", "shear_stress", 1, pdev);
  d.end("CellData");
  d.cells("Polys", sizes);
  return d.finish();
}

std::string vtp_contacts(const World& w) {
  const Bodies& b = w.bodies;
  const Contacts& c = w.contacts;
  const WallContacts& wc = w.wall_contacts;
  const std::size_t n = c.size() + wc.size();
  const Fragments fr = world_fragments(w);
  std::vector<double> pts, nrm, force, point, fn, ft, depth;
  std::vector<std::int32_t> bi, bj, kind;
  std::vector<std::uint8_t> between;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec2 nv{c.nx[k], c.ny[k]};
    xyz(pts, centroid(b, c.i[k]));
    xyz(pts, centroid(b, c.j[k]));
    xyz(nrm, nv);
    xyz(force, c.fn[k] * nv + c.ft[k] * perp(nv));
    xyz(point, {c.px[k], c.py[k]});
    fn.push_back(c.fn[k]);
    ft.push_back(c.ft[k]);
    depth.push_back(contact_depth(c, b, w.config.law, k));
    bi.push_back(c.i[k]);
    bj.push_back(c.j[k]);
    kind.push_back(0);
    between.push_back(fr.label[c.i[k]] != fr.label[c.j[k]] ? 1 : 0);
  }
  // A wall contact: a line from the body's centroid to the contact point.
  for (std::size_t k = 0; k < wc.size(); ++k) {
    const Vec2 nv{wc.nx[k], wc.ny[k]};
    xyz(pts, centroid(b, wc.body[k]));
    xyz(pts, {wc.px[k], wc.py[k]});
    xyz(nrm, nv);
    xyz(force, wc.fn[k] * nv + wc.ft[k] * perp(nv));
    xyz(point, {wc.px[k], wc.py[k]});
    fn.push_back(wc.fn[k]);
    ft.push_back(wc.ft[k]);
    depth.push_back(wc.depth[k]);
    bi.push_back(wc.body[k]);
    bj.push_back(-1 - wc.wall[k]);
    kind.push_back(1);
    between.push_back(1);
  }
  Doc d(w.time, w.step, 2 * n, n, 0);
  d.points(pts);
  d.s += "      <CellData Scalars=\"fn\" Vectors=\"force\">\n";
  data_array(d.s, "Int32", "body_i", 1, bi);
  data_array(d.s, "Int32", "body_j", 1, bj);
  data_array(d.s, "Int32", "kind", 1, kind);
  data_array(d.s, "UInt8", "between_fragments", 1, between);
  data_array(d.s, "Float64", "fn", 1, fn);
  data_array(d.s, "Float64", "ft", 1, ft);
  data_array(d.s, "Float64", "normal", 3, nrm);
  data_array(d.s, "Float64", "force", 3, force);
  data_array(d.s, "Float64", "contact_point", 3, point);
  data_array(d.s, "Float64", "depth", 1, depth);
  d.end("CellData");
  d.cells("Lines", std::vector<std::int64_t>(n, 2));
  return d.finish();
}

std::string vtp_bonds(const World& w) {
  const Bodies& b = w.bodies;
  const Bonds& bd = w.bonds;
  const std::size_t n = bd.size();
  std::vector<double> pts, fn, fs, mom, len;
  std::vector<std::int32_t> id(n), mode(n);
  std::vector<std::uint8_t> intact(n);
  for (std::size_t k = 0; k < n; ++k) {
    xyz(pts, centroid(b, bd.i[k]));
    xyz(pts, centroid(b, bd.j[k]));
    id[k] = static_cast<std::int32_t>(k);
    mode[k] = bd.mode[k];
    intact[k] = bd.intact(k) ? 1 : 0;
    // A broken bond carries nothing; its last fn, fs, moment are those at failure.
    fn.push_back(bd.intact(k) ? bd.fn[k] : 0.0);
    fs.push_back(bd.intact(k) ? bd.fs[k] : 0.0);
    mom.push_back(bd.intact(k) ? bd.moment[k] : 0.0);
  }
  Doc d(w.time, w.step, 2 * n, n, 0);
  d.points(pts);
  d.s += "      <CellData Scalars=\"mode\">\n";
  data_array(d.s, "Int32", "bond_id", 1, id);
  data_array(d.s, "Int32", "body_i", 1, bd.i);
  data_array(d.s, "Int32", "body_j", 1, bd.j);
  data_array(d.s, "Int32", "base", 1, bd.base);
  data_array(d.s, "UInt8", "intact", 1, intact);
  data_array(d.s, "Int32", "mode", 1, mode);
  data_array(d.s, "Float64", "fn", 1, fn);
  data_array(d.s, "Float64", "fs", 1, fs);
  data_array(d.s, "Float64", "moment", 1, mom);
  data_array(d.s, "Float64", "length", 1, bd.length);
  d.end("CellData");
  d.cells("Lines", std::vector<std::int64_t>(n, 2));
  return d.finish();
}

std::string vtp_walls(const World& w) {
  // A wall is the line dot(p, n) = offset; drawn as the segment spanning the
  // bodies' extent along it, plus a tenth of that on each side.
  const Bodies& b = w.bodies;
  const std::size_t n = w.walls.size();
  std::vector<double> pts, nrm, off, vel, fn, ft, stress, target;
  std::vector<std::int32_t> id(n), contacts(n), mode(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Wall& wl = w.walls[k];
    const Vec2 t = perp(wl.normal);
    double lo = 0.0, hi = 0.0;
    bool any = false;
    for (std::size_t i = 0; i < b.size(); ++i) {
      const Rot q{b.qc[i], b.qs[i]};
      for (int v = b.vbegin[i]; v < b.vbegin[i] + b.vcount[i]; ++v) {
        const double s_t = dot(centroid(b, i) + rotate(q, b.local[v]), t);
        lo = any ? std::min(lo, s_t) : s_t;
        hi = any ? std::max(hi, s_t) : s_t;
        any = true;
      }
    }
    const double pad = any ? 0.1 * (hi - lo) : 0.5 * wl.length;
    if (!any) lo = hi = 0.0;
    const Vec2 base = wl.offset * wl.normal;
    xyz(pts, base + (lo - pad) * t);
    xyz(pts, base + (hi + pad) * t);
    id[k] = static_cast<std::int32_t>(k);
    contacts[k] = wl.contacts;
    mode[k] = static_cast<std::int32_t>(wl.mode);
    xyz(nrm, wl.normal);
    off.push_back(wl.offset);
    vel.push_back(wl.velocity);
    fn.push_back(wl.force_n);
    ft.push_back(wl.force_t);
    stress.push_back(wl.stress);
    target.push_back(wl.target_stress);
  }
  Doc d(w.time, w.step, 2 * n, n, 0);
  d.points(pts);
  d.s += "      <CellData Scalars=\"stress\" Vectors=\"normal\">\n";
  data_array(d.s, "Int32", "wall_id", 1, id);
  data_array(d.s, "Int32", "mode", 1, mode);
  data_array(d.s, "Float64", "normal", 3, nrm);
  data_array(d.s, "Float64", "offset", 1, off);
  data_array(d.s, "Float64", "velocity", 1, vel);
  data_array(d.s, "Float64", "force_n", 1, fn);
  data_array(d.s, "Float64", "force_t", 1, ft);
  data_array(d.s, "Float64", "stress", 1, stress);
  data_array(d.s, "Float64", "target_stress", 1, target);
  data_array(d.s, "Int32", "contacts", 1, contacts);
  d.end("CellData");
  d.cells("Lines", std::vector<std::int64_t>(n, 2));
  return d.finish();
}

std::string vtp_centroids(const World& w) {
  // One vertex per body with its data as point data: what ParaView's Glyph
  // filter needs (arrows by velocity, discs scaled by radius).
  const Bodies& b = w.bodies;
  const std::size_t n = b.size();
  const Fragments fr = world_fragments(w);
  const auto stress = body_stresses(w);
  std::vector<double> pts, vel, radius, pmean;
  std::vector<std::int32_t> id(n), frag(fr.label.begin(), fr.label.end());
  std::iota(id.begin(), id.end(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    xyz(pts, centroid(b, i));
    xyz(vel, {b.vx[i], b.vy[i]});
    radius.push_back(std::sqrt(b.area[i] / std::numbers::pi));
    const Principal p = principal(stress[i]);
    pmean.push_back(0.5 * (p.s1 + p.s3));
  }
  Doc d(w.time, w.step, n, 0, 0, n);
  d.points(pts);
  d.s += "      <PointData Scalars=\"base\" Vectors=\"velocity\">\n";
  data_array(d.s, "Int32", "body_id", 1, id);
  data_array(d.s, "Int32", "base", 1, b.base);
  data_array(d.s, "Int32", "fragment", 1, frag);
  data_array(d.s, "Float64", "velocity", 3, vel);
  data_array(d.s, "Float64", "angular_velocity", 1, b.w);
  data_array(d.s, "Float64", "radius", 1, radius);
  data_array(d.s, "Float64", "mean_stress", 1, pmean);
  d.end("PointData");
  d.cells("Verts", std::vector<std::int64_t>(n, 1));
  return d.finish();
}

VtkFiles export_vtk(const World& w, const std::string& dir, const std::string& stem) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw FileError(dir + ": cannot create folder: " + ec.message());
  VtkFiles f;
  f.bodies = (fs::path(dir) / (stem + "_bodies.vtp")).string();
  f.contacts = (fs::path(dir) / (stem + "_contacts.vtp")).string();
  f.bonds = (fs::path(dir) / (stem + "_bonds.vtp")).string();
  write_text(f.bodies, vtp_bodies(w));
  write_text(f.contacts, vtp_contacts(w));
  write_text(f.bonds, vtp_bonds(w));
  f.walls = (fs::path(dir) / (stem + "_walls.vtp")).string();
  f.centroids = (fs::path(dir) / (stem + "_centroids.vtp")).string();
  write_text(f.walls, vtp_walls(w));
  write_text(f.centroids, vtp_centroids(w));
  f.n_bodies = w.bodies.size();
  f.n_points = w.bodies.vertex_count();
  f.n_contacts = w.contacts.size() + w.wall_contacts.size();
  f.n_bonds = w.bonds.size();
  f.step = w.step;
  f.time = w.time;
  return f;
}

void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries) {
  std::string s =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const auto& e : entries) {
    s += "    <DataSet timestep=\"";
    put(s, e.time);
    s += "\" group=\"\" part=\"" + std::to_string(e.part) + "\" file=\"" + xml_escape(e.file) + "\"/>\n";
  }
  s += "  </Collection>\n</VTKFile>\n";
  write_text(path, s);
}

std::vector<VtkFiles> export_vtk_series(const std::vector<std::string>& files, const std::string& dir) {
  // Stems: the file name (plus the step for a record's states); the parent
  // folder in front when two files share a name (every test writes final.brc);
  // then a counter if still equal.
  std::map<std::string, std::set<std::string>> paths_of;
  for (const auto& path : files) paths_of[fs::path(path).stem().string()].insert(path);
  std::map<std::string, int> used;
  std::vector<VtkFiles> out;
  auto write = [&](const std::string& path, const World& w, bool from_record) {
    const std::string name = fs::path(path).stem().string();
    std::string stem = name;
    if (paths_of[name].size() > 1) {
      const std::string parent = fs::absolute(fs::path(path)).parent_path().filename().string();
      if (!parent.empty()) stem = parent + "_" + stem;
    }
    if (from_record) stem += "_" + std::to_string(w.step);
    if (const int u = used[stem]++; u > 0) stem += "_" + std::to_string(u);
    out.push_back(export_vtk(w, dir, stem));
  };
  // One state in memory at a time: a checkpoint is one state, a record has
  // one per checkpoint chunk.
  for (const auto& path : files) {
    const InputFile f(path);
    if (file_kind(f.head(12)) == FileKind::record) {
      const RecordReader rec(f);
      if (rec.checkpoint_chunks().empty()) throw FileError(path + ": record holds no complete checkpoint");
      for (const std::size_t c : rec.checkpoint_chunks()) write(path, rec.checkpoint(rec.chunks()[c]).world, true);
    } else {
      write(path, load_checkpoint(f).world, false);
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const VtkFiles& a, const VtkFiles& b) { return a.time < b.time; });
  std::vector<PvdEntry> pvd;
  for (const auto& f : out) {
    pvd.push_back({f.time, 0, fs::path(f.bodies).filename().string()});
    pvd.push_back({f.time, 1, fs::path(f.contacts).filename().string()});
    pvd.push_back({f.time, 2, fs::path(f.bonds).filename().string()});
    pvd.push_back({f.time, 3, fs::path(f.walls).filename().string()});
    pvd.push_back({f.time, 4, fs::path(f.centroids).filename().string()});
  }
  write_pvd((fs::path(dir) / "series.pvd").string(), pvd);
  return out;
}

}  // namespace breccia
