// breccia snapshot FILE -o out.png: a picture of one state (the paper's fig. 2):
// polygons coloured by base particle or fragment, broken bonds marked, force
// chains as lines between centroids with width proportional to the normal
// force. The state is written as JSON and drawn by tools/plot/breccia_plot.py;
// --json and --rose-csv keep that data (breccia plot reads it for the roses
// and the grading curves).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "commands.hpp"
#include "geom/polygon.hpp"
#include "format/file_io.hpp"
#include "format/record.hpp"
#include "format/safe_write.hpp"
#include "measure/fabric.hpp"
#include "measure/sample.hpp"

#include <nlohmann/json.hpp>

namespace breccia::cli {

// In cmd_plot.cpp.
int run_plot_script(const std::vector<std::string>& args, const char* who);

namespace {

namespace fs = std::filesystem;

/// The state document, built with nlohmann-json (NaN and infinities become
/// null; strings that are not UTF-8 get U+FFFD) behind a small builder: one
/// object level open at a time below the top.
class Json {
 public:
  void num(const char* k, double v) { cur()[k] = std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr; }
  void count(const char* k, std::int64_t v) { cur()[k] = v; }
  void str(const char* k, const std::string& v) { cur()[k] = v; }
  template <class T>
  void arr(const char* k, const std::vector<T>& v) {
    auto a = nlohmann::ordered_json::array();
    for (const T x : v) {
      if constexpr (std::is_floating_point_v<T>)
        a.push_back(std::isfinite(x) ? nlohmann::ordered_json(x) : nullptr);
      else
        a.push_back(x);
    }
    cur()[k] = std::move(a);
  }
  void open(const char* k) { open_ = k; root_[k] = nlohmann::ordered_json::object(); }
  void close() { open_.clear(); }
  std::string done() const { return root_.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n"; }

 private:
  nlohmann::ordered_json& cur() { return open_.empty() ? root_ : root_[open_]; }
  nlohmann::ordered_json root_ = nlohmann::ordered_json::object();
  std::string open_;
};

/// Everything the pictures and the campaign figures need from one state.
std::string state_json(const World& w, const std::string& path, int bins) {
  const Bodies& b = w.bodies;
  const Fragments fr = world_fragments(w);
  Json j;
  j.str("file", path);
  j.count("step", w.step);
  j.num("time_s", w.time);
  // Bodies: centroid, base, fragment, area, and the world-frame polygon as a
  // slice [vbegin, vbegin + vcount) of the flat vertex arrays.
  std::vector<double> vx, vy;
  std::vector<int> vbegin, vcount;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const Rot q{b.qc[i], b.qs[i]};
    vbegin.push_back(static_cast<int>(vx.size()));
    vcount.push_back(b.vcount[i]);
    for (int v = b.vbegin[i]; v < b.vbegin[i] + b.vcount[i]; ++v) {
      const Vec2 p = Vec2{b.x[i], b.y[i]} + rotate(q, b.local[v]);
      vx.push_back(p.x);
      vy.push_back(p.y);
    }
  }
  j.open("bodies");
  j.arr("x", b.x);
  j.arr("y", b.y);
  j.arr("base", b.base);
  j.arr("fragment", fr.label);
  j.arr("area", b.area);
  j.arr("vbegin", vbegin);
  j.arr("vcount", vcount);
  j.arr("vx", vx);
  j.arr("vy", vy);
  j.close();
  const Contacts& c = w.contacts;
  std::vector<int> between;
  for (std::size_t k = 0; k < c.size(); ++k) between.push_back(fr.label[c.i[k]] != fr.label[c.j[k]]);
  j.open("contacts");
  j.arr("i", c.i);
  j.arr("j", c.j);
  j.arr("fn", c.fn);
  j.arr("ft", c.ft);
  j.arr("nx", c.nx);
  j.arr("ny", c.ny);
  j.arr("px", c.px);
  j.arr("py", c.py);
  j.arr("between_fragments", between);
  j.close();
  const WallContacts& wc = w.wall_contacts;
  j.open("wall_contacts");
  j.arr("body", wc.body);
  j.arr("fn", wc.fn);
  j.arr("px", wc.px);
  j.arr("py", wc.py);
  j.close();
  // Bonds: the shared edge each one sits on (midpoint +- half its length
  // along the edge, in i's frame), so that a broken bond is drawn as a crack.
  const Bonds& d = w.bonds;
  std::vector<double> ex0, ey0, ex1, ey1;
  std::vector<int> mode;
  for (std::size_t k = 0; k < d.size(); ++k) {
    const std::int32_t i = d.i[k];
    const Rot q{b.qc[i], b.qs[i]};
    const Vec2 m = Vec2{b.x[i], b.y[i]} + rotate(q, {d.aix[k], d.aiy[k]});
    const Vec2 t = perp(rotate(q, {d.nix[k], d.niy[k]}));
    const Vec2 a = m - 0.5 * d.length[k] * t, e = m + 0.5 * d.length[k] * t;
    ex0.push_back(a.x);
    ey0.push_back(a.y);
    ex1.push_back(e.x);
    ey1.push_back(e.y);
    mode.push_back(d.mode[k]);
  }
  j.open("bonds");
  j.arr("i", d.i);
  j.arr("j", d.j);
  j.arr("base", d.base);
  j.arr("mode", mode);
  j.arr("x0", ex0);
  j.arr("y0", ey0);
  j.arr("x1", ex1);
  j.arr("y1", ey1);
  j.close();
  // Walls as lines dot(p, n) = offset (drawn clipped to the picture).
  std::vector<double> wnx, wny, woff;
  for (const auto& wl : w.walls) {
    wnx.push_back(wl.normal.x);
    wny.push_back(wl.normal.y);
    woff.push_back(wl.offset);
  }
  j.open("walls");
  j.arr("nx", wnx);
  j.arr("ny", wny);
  j.arr("offset", woff);
  j.close();
  // The fabric and force roses of the contacts between fragments (the
  // contacts the campaign's anisotropy measure uses), and its coefficients.
  const auto cs = fragment_contact_samples(w, fr);
  const auto rs = rose(cs, bins);
  std::vector<double> lo, hi, frac, mfn, mft;
  std::vector<int> cnt;
  for (const auto& r : rs) {
    lo.push_back(r.theta_lo);
    hi.push_back(r.theta_hi);
    frac.push_back(r.fraction);
    mfn.push_back(r.mean_fn);
    mft.push_back(r.mean_ft);
    cnt.push_back(r.count);
  }
  j.open("rose");
  j.arr("theta_lo", lo);
  j.arr("theta_hi", hi);
  j.arr("fraction", frac);
  j.arr("mean_fn", mfn);
  j.arr("mean_ft", mft);
  j.arr("count", cnt);
  j.close();
  const Anisotropy an = cs.size() >= 4 ? anisotropy_binned(cs, 18) : Anisotropy{};
  j.open("anisotropy");
  j.num("a", an.a);
  j.num("theta_a", an.theta_a);
  j.num("a_n", an.a_n);
  j.num("theta_n", an.theta_n);
  j.num("a_t", an.a_t);
  j.num("theta_t", an.theta_t);
  j.num("f0", an.f0);
  j.count("contacts", an.n);
  j.close();
  // Grading: before shearing every base particle is whole (one fragment per
  // base particle, its sub-particles' areas summed); after, the fragments.
  // Base ids need not be contiguous: only those some body carries count.
  int max_base = 0;
  for (const auto x : b.base) max_base = std::max(max_base, x + 1);
  std::vector<double> by_id(static_cast<std::size_t>(max_base), 0.0);
  for (std::size_t i = 0; i < b.size(); ++i)
    if (b.base[i] >= 0) by_id[b.base[i]] += b.area[i];
  std::vector<double> base_area, base_d, frag_d;
  for (const double a : by_id)
    if (a > 0.0) {
      base_area.push_back(a);
      base_d.push_back(equivalent_diameter(a));
    }
  const int n_base = static_cast<int>(base_area.size());
  const auto frag_area = fragment_areas(fr, b.area);
  for (const double a : frag_area) frag_d.push_back(equivalent_diameter(a));
  j.open("grading");
  j.arr("initial_area", base_area);
  j.arr("initial_diameter", base_d);
  j.arr("fragment_area", frag_area);
  j.arr("fragment_diameter", frag_d);
  j.close();
  std::size_t intact = 0;
  for (std::size_t k = 0; k < d.size(); ++k) intact += d.intact(k);
  j.open("counts");
  j.count("bodies", static_cast<std::int64_t>(b.size()));
  j.count("vertices", static_cast<std::int64_t>(b.vertex_count()));
  j.count("contacts", static_cast<std::int64_t>(c.size()));
  j.count("wall_contacts", static_cast<std::int64_t>(wc.size()));
  j.count("bonds", static_cast<std::int64_t>(d.size()));
  j.count("bonds_intact", static_cast<std::int64_t>(intact));
  j.count("fragments", fr.count);
  j.count("base_particles", n_base);
  j.close();
  return j.done();
}

std::string rose_csv(const World& w, int bins) {
  const Fragments fr = world_fragments(w);
  std::string s = "theta_lo_rad,theta_hi_rad,fraction,count,mean_fn_n,mean_ft_n\n";
  char buf[256];
  for (const auto& r : rose(fragment_contact_samples(w, fr), bins)) {
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%d,%.17g,%.17g\n", r.theta_lo, r.theta_hi, r.fraction,
                  r.count, r.mean_fn, r.mean_ft);
    s += buf;
  }
  return s;
}

void write_text(const std::string& path, const std::string& text) { write_text_atomic(path, text); }

}  // namespace

void add_snapshot(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("snapshot", "draw a state: particles, cracks and force chains (PNG)");
  struct Opts {
    std::string file, out, color = "base", json, rose, title;
    int bins = 36;
    bool no_forces = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("file", o->file, "checkpoint (.brc) or run record (its last state)")->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", o->out, "the picture (.png)");
  cmd->add_option("--color", o->color, "colour polygons by base particle or by fragment")
      ->check(CLI::IsMember({"base", "fragment"}))->capture_default_str();
  cmd->add_option("--title", o->title, "title of the picture (default: the file and its step)");
  cmd->add_flag("--no-forces", o->no_forces, "leave out the force chains");
  cmd->add_option("--json", o->json, "also write the state's data as JSON (what the picture is drawn from)");
  cmd->add_option("--rose-csv", o->rose, "write the rose diagram of contact normals and mean forces as CSV");
  cmd->add_option("--bins", o->bins, "sectors of the rose over 360 degrees")->check(CLI::Range(4, 720))
      ->capture_default_str();
  cmd->footer("The picture needs /usr/bin/python3 with Debian's python3-numpy and python3-matplotlib.");
  cmd->callback([o, &exit_code] {
    if (o->out.empty() && o->json.empty() && o->rose.empty())
      throw CLI::ValidationError("snapshot", "nothing to write: give -o OUT.png, --json OUT or --rose-csv OUT");
    // Refused before any work (the script applies the same rules when it writes).
    require_parent_folder(o->out, "-o");
    require_parent_folder(o->json, "--json");
    require_parent_folder(o->rose, "--rose-csv");
    if (!o->out.empty()) (void)resolve_write_target(o->out);
    const LoadedCheckpoint c = load_any_state(o->file);
    exit_code = 0;
    if (!o->rose.empty()) write_text(o->rose, rose_csv(c.world, o->bins));
    if (o->json.empty() && o->out.empty()) return;
    const std::string doc = state_json(c.world, o->file, o->bins);
    // Without --json the data goes to a temporary folder, removed however this ends.
    struct TempDir {
      std::string path;
      ~TempDir() {
        std::error_code ec;
        if (!path.empty()) fs::remove_all(path, ec);
      }
    } tmp;
    std::string json = o->json;
    if (json.empty()) {
      std::string tmpl = (fs::temp_directory_path() / "breccia-snapshot-XXXXXX").string();
      if (!mkdtemp(tmpl.data()))
        throw FileError("cannot create a temporary folder in " + fs::temp_directory_path().string());
      tmp.path = tmpl;
      json = tmp.path + "/state.json";
    }
    write_text(json, doc);
    if (!o->out.empty()) {
      std::vector<std::string> args{"snapshot", json, "-o", o->out, "--color", o->color};
      if (!o->title.empty()) args.insert(args.end(), {"--title", o->title});
      if (o->no_forces) args.push_back("--no-forces");
      exit_code = run_plot_script(args, "snapshot");
    }
  });
}

}  // namespace breccia::cli
