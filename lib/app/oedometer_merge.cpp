#include "app/oedometer_merge.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/json_file.hpp"
#include "format/file_io.hpp"
#include "format/safe_write.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace breccia {
namespace {

std::string g(double v, const char* f = "%.6g") {
  if (!std::isfinite(v)) return "";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string file_hash(const std::string& path, const std::string& dir) {
  try {
    return hex64(InputFile(path).hash());
  } catch (const FileError& e) {
    throw MergeError(std::string("refusing to merge ") + dir + ": " + e.what());
  }
}

OedometerStageRow read_stage(const OrderedJson& e, const std::string& where) {
  const JsonFields f(e, where);
  OedometerStageRow s;
  s.stage = static_cast<int>(f.integer("stage", 0, INT32_MAX));
  s.kind = f.string("kind");
  s.target = f.number("target_pa", true);
  s.sigma_v = f.number("sigma_v_pa", true);
  s.sigma_h = f.number("sigma_h_pa", true);
  s.k0 = f.number("k0", true);
  s.void_ratio = f.number("void_ratio", true);
  s.porosity = f.number("porosity", true);
  s.bonds_broken = static_cast<int>(f.integer("bonds_broken", 0, INT32_MAX));
  s.fragments = static_cast<int>(f.integer("fragments", 0, INT32_MAX));
  s.hardin_br = f.number("hardin_br", true);
  s.einav_br = f.number("einav_br", true);
  s.fractal_dimension = f.number("fractal_dimension", true);
  s.balanced = f.boolean("balanced");
  return s;
}

// The loading stage of the largest stress (the last "load" row, or stage 0).
const OedometerStageRow* top_stage(const OedometerRow& r) {
  const OedometerStageRow* top = nullptr;
  for (const OedometerStageRow& s : r.stages)
    if (s.kind != "unload") top = &s;
  return top;
}

// Whether B_r never falls along the loading stages, and its largest fall.
double br_largest_fall(const OedometerRow& r) {
  double fall = 0.0, best = 0.0;
  for (const OedometerStageRow& s : r.stages) {
    if (s.kind == "unload") break;
    fall = std::max(fall, best - s.hardin_br);
    best = std::max(best, s.hardin_br);
  }
  return fall;
}

std::string tests_csv(const std::vector<OedometerRow>& rows) {
  std::ostringstream o;
  o << "name,series,seed_index,grains,cells,bonds,e_after_compaction,e_at_max,sigma_v_max_pa,yield_stress_pa,"
       "cc,cc_r2,cc_from_pa,cc_to_pa,cc_points,cs,cs_r2,cs_points,bonds_broken_pct_at_max,hardin_br_at_max,"
       "einav_br_at_max,fractal_dimension_at_max,k0_at_max,stages_capped,steps,state_hash\n";
  for (const OedometerRow& r : rows) {
    const OedometerStageRow* t = top_stage(r);
    const double e0 = r.stages.empty() ? NAN : r.stages.front().void_ratio;
    o << r.name << "," << r.series << "," << r.seed_index << "," << r.grains << "," << r.cells << "," << r.bonds
      << "," << g(e0, "%.9g") << "," << g(t ? t->void_ratio : NAN, "%.9g") << "," << g(t ? t->sigma_v : NAN) << ","
      << g(r.yield_stress) << "," << g(r.cc) << "," << g(r.cc_r2) << "," << g(r.cc_from) << "," << g(r.cc_to) << ","
      << r.cc_points << "," << g(r.cs) << "," << g(r.cs_r2) << "," << r.cs_points << ","
      << g(t && r.bonds > 0 ? 100.0 * t->bonds_broken / r.bonds : 0.0) << "," << g(t ? t->hardin_br : NAN) << ","
      << g(t ? t->einav_br : NAN) << "," << g(t ? t->fractal_dimension : NAN) << "," << g(t ? t->k0 : NAN) << ","
      << r.stages_capped << "," << r.steps << "," << r.state_hash << "\n";
  }
  return o.str();
}

std::string stages_csv(const std::vector<OedometerRow>& rows) {
  std::ostringstream o;
  o << "name,series,seed_index,stage,kind,target_pa,sigma_v_pa,sigma_h_pa,k0,void_ratio,porosity,bonds_broken,"
       "fragments,hardin_br,einav_br,fractal_dimension,balanced\n";
  for (const OedometerRow& r : rows)
    for (const OedometerStageRow& s : r.stages)
      o << r.name << "," << r.series << "," << r.seed_index << "," << s.stage << "," << s.kind << "," << g(s.target)
        << "," << g(s.sigma_v, "%.9g") << "," << g(s.sigma_h, "%.9g") << "," << g(s.k0) << ","
        << g(s.void_ratio, "%.9g") << "," << g(s.porosity, "%.9g") << "," << s.bonds_broken << "," << s.fragments
        << "," << g(s.hardin_br) << "," << g(s.einav_br) << "," << g(s.fractal_dimension) << ","
        << (s.balanced ? 1 : 0) << "\n";
  return o.str();
}

void test_md(std::ostringstream& md, const OedometerRow& r) {
  md << "\n### " << r.name << "\n\n| stage | kind | sigma_v (MPa) | e | n | K0 | bonds broken | fragments | B_r | "
        "B_r* | D | balanced |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const OedometerStageRow& s : r.stages)
    md << "| " << s.stage << " | " << s.kind << " | " << g(s.sigma_v / 1e6, "%.4g") << " | "
       << g(s.void_ratio, "%.4f") << " | " << g(s.porosity, "%.4f") << " | " << g(s.k0, "%.3f") << " | "
       << s.bonds_broken << " | " << s.fragments << " | " << g(s.hardin_br, "%.4f") << " | "
       << g(s.einav_br, "%.4f") << " | " << g(s.fractal_dimension, "%.3f") << " | " << (s.balanced ? "yes" : "**no**")
       << " |\n";
  const double fall = br_largest_fall(r);
  md << "\nB_r along the loading stages: " << (fall == 0.0 ? "never falls" : "falls by up to " + g(fall, "%.4f"))
     << ".\n";
}

std::string oedometer_md(const std::vector<OedometerRow>& rows, bool quick, const std::string& note) {
  std::ostringstream md;
  md << "# Oedometer compression: e-log sigma_v, yield stress, C_c, C_s and breakage\n\n"
        "e = A_box / A_cells - 1, n = 1 - A_cells / A_box (2D); sigma_v the top platen's stress, K0 = sigma_h / "
        "sigma_v.\nYield: the loading stage of the largest curvature of e against log10 sigma_v. C_c: minus the "
        "least-squares\nslope of e against log10 sigma_v over the loading stages from the yield on; C_s the same "
        "over the unloading\nstages (from the largest stress down). B_r: Hardin's, the cut-off the smallest cell; "
        "B_r*: Einav's, towards\nthe fractal grading of exponent 0.5; D: the fractal dimension of N(>= d) ~ d^-D "
        "(docs/model.md section 10).\n\n";
  if (!note.empty()) md << note << "\n\n";
  if (quick)
    md << "> **--quick run**: 40 grains, one stage per doubling up to 16 x the first. A smoke test, not a result to "
          "quote.\n\n";
  md << "| test | e after compaction | e at sigma_max | sigma_max (MPa) | yield (MPa) | C_c (R^2, points, MPa range) | "
        "C_s (R^2) | bonds broken (%) | B_r | B_r* | D | capped stages |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const OedometerRow& r : rows) {
    const OedometerStageRow* t = top_stage(r);
    md << "| " << r.name << " | " << (r.stages.empty() ? "" : g(r.stages.front().void_ratio, "%.4f")) << " | "
       << (t ? g(t->void_ratio, "%.4f") : "") << " | " << (t ? g(t->sigma_v / 1e6, "%.4g") : "") << " | "
       << (std::isfinite(r.yield_stress) ? g(r.yield_stress / 1e6, "%.4g") : "-") << " | "
       << (r.cc_points >= 2 ? g(r.cc, "%.4f") + " (" + g(r.cc_r2, "%.3f") + ", " + std::to_string(r.cc_points) +
                                  ", " + g(r.cc_from / 1e6, "%.3g") + "-" + g(r.cc_to / 1e6, "%.3g") + ")"
                            : "-")
       << " | " << (r.cs_points >= 2 ? g(r.cs, "%.4f") + " (" + g(r.cs_r2, "%.3f") + ")" : "-") << " | "
       << g(t && r.bonds > 0 ? 100.0 * t->bonds_broken / r.bonds : 0.0, "%.2f") << " | "
       << (t ? g(t->hardin_br, "%.4f") : "") << " | " << (t ? g(t->einav_br, "%.4f") : "") << " | "
       << (t ? g(t->fractal_dimension, "%.3f") : "") << " | " << r.stages_capped << " |\n";
  }
  for (const OedometerRow& r : rows) test_md(md, r);
  return md.str();
}

}  // namespace

OedometerRow read_oedometer_summary(const std::string& path) {
  const OrderedJson j = read_json_file(path, "summary");
  const JsonFields f(j, path);
  if (!f.has("test") || f.string("test") != "oedometer")
    throw std::runtime_error(path + " is not an oedometer test's summary");
  OedometerRow r;
  r.name = f.string("name");
  r.series = f.string("series");
  r.seed_index = static_cast<int>(f.integer("seed_index", 0, INT32_MAX));
  r.grains = static_cast<int>(f.integer("grains", 0, INT32_MAX));
  r.cells = static_cast<int>(f.integer("cells", 0, INT32_MAX));
  r.bonds = static_cast<int>(f.integer("bonds", 0, INT32_MAX));
  r.stages_capped = static_cast<int>(f.integer("stages_capped", 0, INT32_MAX));
  r.yield_stress = f.sub("yield").number("stress_pa", true);
  const JsonFields cc = f.sub("compression_index"), cs = f.sub("swelling_index");
  r.cc = cc.number("index", true);
  r.cc_r2 = cc.number("r2", true);
  r.cc_from = cc.number("from_pa", true);
  r.cc_to = cc.number("to_pa", true);
  r.cc_points = static_cast<int>(cc.integer("points", 0, INT32_MAX));
  r.cs = cs.number("index", true);
  r.cs_r2 = cs.number("r2", true);
  r.cs_points = static_cast<int>(cs.integer("points", 0, INT32_MAX));
  r.steps = f.integer("steps", 0, INT64_MAX);
  r.wall_seconds = f.number("wall_seconds", true);
  r.state_hash = f.string("state_hash");
  const OrderedJson& st = f.at("stages");
  if (!st.is_array()) f.fail("stages", "must be an array");
  for (std::size_t k = 0; k < st.size(); ++k)
    r.stages.push_back(read_stage(st[k], path + ": stages[" + std::to_string(k) + "]"));
  return r;
}

void write_oedometer_tables(const std::vector<OedometerRow>& rows, const std::string& dir, bool quick,
                            const std::string& note) {
  write_text_atomic(dir + "/oedometer.csv", tests_csv(rows));
  write_text_atomic(dir + "/oedometer_stages.csv", stages_csv(rows));
  write_text_atomic(dir + "/oedometer.md", oedometer_md(rows, quick, note));
}

MergeReport merge_oedometer_campaign(const std::string& dir, Plan plan) {
  MergeReport rep;
  rep.plan = std::move(plan);
  std::string foreign;
  std::vector<OedometerRow> rows;
  for (const auto& t : rep.plan.tests) {
    const std::string tdir = complete_unit_dir(dir, t, rep, foreign);
    if (tdir.empty()) continue;
    try {
      rows.push_back(read_oedometer_summary(tdir + "/summary.json"));
    } catch (const std::exception& e) {
      rep.missing.emplace_back(t.name, std::string("incomplete: ") + e.what());
      continue;
    }
    TestResult r;
    r.oedometer = true;
    r.name = t.name;
    r.series = t.series;
    r.seed_index = t.seed_index;
    r.seed = t.seed;
    r.steps = rows.back().steps;
    r.wall_seconds = rows.back().wall_seconds;
    r.state_hash = rows.back().state_hash;
    r.dir = tdir;
    rep.results.push_back(std::move(r));
  }
  if (!foreign.empty())
    throw MergeError("refusing to merge " + dir + ": these test folders hold runs of another scenario or build" +
                     foreign + "\n(re-run those tests, or merge each campaign in its own folder)");
  std::string note;
  if (!rep.missing.empty()) {
    note = "> **incomplete campaign**: " + std::to_string(rep.missing.size()) + " of " +
           std::to_string(rep.plan.tests.size()) + " tests missing:";
    for (const auto& [name, why] : rep.missing) note += "\n> - " + name + ": " + why;
  }
  write_oedometer_tables(rows, dir, rep.plan.quick, note);
  json tests = json::array();
  std::error_code ec;
  for (const auto& r : rep.results) {
    json files = json::object();
    for (const char* f : {"stages.csv", "grading.csv", "curve.csv", "breaks.csv", "final.brc"})
      if (fs::exists(r.dir + "/" + f, ec)) files[f] = file_hash(r.dir + "/" + f, dir);
    tests.push_back({{"name", r.name}, {"state_hash", r.state_hash}, {"steps", r.steps}, {"files", files}});
  }
  json missing = json::array();
  for (const auto& [name, why] : rep.missing) missing.push_back({{"name", name}, {"why", why}});
  json j;
  j["scenario"] = rep.plan.scenario_name;
  j["test"] = "oedometer";
  j["quick"] = rep.plan.quick;
  j["scenario_hash"] = rep.plan.scenario_hash;
  j["layout_hash"] = rep.plan.layout_hash;
  j["breccia_version"] = rep.plan.version;
  j["planned"] = rep.plan.tests.size();
  j["complete"] = rep.results.size();
  j["tests"] = tests;
  j["missing"] = missing;
  j["oedometer_csv"] = file_hash(dir + "/oedometer.csv", dir);
  write_text_atomic(dir + "/manifest.json", j.dump(2) + "\n");
  return rep;
}

}  // namespace breccia
