#include "app/merge.hpp"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "app/crush_merge.hpp"
#include "app/oedometer_merge.hpp"
#include "app/json_file.hpp"
#include "format/file_io.hpp"
#include "app/path_name.hpp"
#include "app/table3.hpp"
#include "app/test_unit.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace breccia {
namespace {

// The hashes of a complete test's result files: one that cannot be read (not
// a regular file) refuses the merge.
json file_hashes(const TestResult& r, const std::string& dir) {
  json files = json::object();
  std::error_code ec;
  for (const char* f : {"curves.csv", "breaks.csv", "final.brc", "peak.brc"}) {
    if (!fs::exists(r.dir + "/" + f, ec)) continue;
    try {
      files[f] = hex64(InputFile(r.dir + "/" + f).hash());
    } catch (const FileError& e) {
      throw MergeError(std::string("refusing to merge ") + dir + ": " + e.what());
    }
  }
  return files;
}

}  // namespace

TestResult read_summary(const std::string& path) {
  const OrderedJson j = read_json_file(path, "summary");
  const JsonFields f(j, path);
  TestResult r;
  // Numbers written as null (NaN) read back as NaN; which test it is comes
  // from the plan, but must still be of its type.
  r.name = f.string("name");
  const std::string series = f.string("series");
  r.series = series_code(series);
  if (!r.series) f.fail("series", "\"" + series + "\" is not A, B or B-inf");
  r.sigma3_mpa = f.number("sigma3_mpa", true);
  r.seed_index = static_cast<int>(f.integer("seed_index", 0, INT32_MAX));
  r.seed = f.unsigned_integer("seed");
  r.phi_peak_deg = f.number("phi_peak_deg", true);
  r.axial_strain_at_peak = f.number("axial_strain_at_peak", true);
  r.phi_residual_deg = f.number("phi_residual_deg", true);
  if (f.has("peak_reached") && !f.at("peak_reached").is_null()) r.peak_reached = f.boolean("peak_reached");
  r.bonds_broken_pct = f.number("bonds_broken_pct", true);
  r.bonds_broken_pct_third = f.number("bonds_broken_pct_at_third_of_strain", true);
  r.particles_broken_pct = f.number("particles_broken_pct", true);
  const JsonFields b = f.sub("breaks");
  r.breaks_tension = static_cast<int>(b.integer("tension", 0, INT32_MAX));
  r.breaks_compression = static_cast<int>(b.integer("compression", 0, INT32_MAX));
  r.breaks_shear = static_cast<int>(b.integer("shear", 0, INT32_MAX));
  r.volumetric_strain_final = f.number("volumetric_strain_final", true);
  r.max_dilation = f.number("max_dilation", true);
  r.z_initial = f.number("z_initial", true);
  r.z_final = f.number("z_final", true);
  r.marsal_bg = f.number("marsal_bg_pct", true);
  r.hardin_br = f.number("hardin_br", true);
  r.max_overlap_rel = f.number("max_overlap_rel", true);
  const JsonFields l = f.sub("lateral_stress_error");
  r.lateral_error_max = l.number("max", true);
  r.lateral_error_mean = l.number("mean", true);
  r.lateral_error_at_peak = l.number("at_peak", true);
  const JsonFields c = f.sub("calibration");
  r.stiffness_scale = c.number("contact_stiffness_scale", true);
  r.strength_scale = c.number("strength_scale", true);
  r.dt = c.number("dt_s", true);
  r.damp_t = c.number("damping_translational_per_s", true);
  r.damp_r = c.number("damping_rotational_per_s", true);
  r.damping_stress_ratio = c.number("damping_stress_over_sigma3", true);
  r.bodies = static_cast<int>(f.integer("bodies", 0, INT32_MAX));
  r.bonds = static_cast<int>(f.integer("bonds", 0, INT32_MAX));
  r.breaks = static_cast<int>(f.integer("breaks_total", 0, INT32_MAX));
  r.steps = f.integer("steps", 0, INT64_MAX);
  r.compaction_steps = f.integer("compaction_steps", 0, INT64_MAX);
  r.compaction_converged = f.boolean("compaction_converged");
  r.wall_seconds = f.number("wall_seconds", true);
  r.state_hash = f.string("state_hash");
  r.warning = f.has("warning") ? f.string("warning") : "";
  r.error = f.has("error") ? f.string("error") : "";
  r.dir = fs::path(path).parent_path().string();
  return r;
}

std::string complete_unit_dir(const std::string& dir, const PlannedTest& t, MergeReport& rep, std::string& foreign) {
  std::string tdir = path_in(dir, t.name, "test name");
  const UnitStatus st = unit_status(t, tdir);
  if (st.state == UnitState::foreign) foreign += "\n  " + t.name + ": " + st.reason;
  if (st.state == UnitState::missing) rep.missing.emplace_back(t.name, st.reason);
  return st.state == UnitState::complete ? tdir : std::string();
}

MergeReport merge_campaign(const std::string& dir) {
  MergeReport rep;
  std::error_code ec;
  if (!fs::exists(dir + "/plan.json", ec))
    throw MergeError(dir + " has no plan.json: not a plan folder (written by `breccia plan` or `breccia run`)");
  try {
    rep.plan = read_plan(dir);
  } catch (const std::exception& e) {
    throw MergeError(e.what());
  }
  // A crush campaign has its own tables (app/crush_merge.hpp).
  if (!rep.plan.tests.empty() && rep.plan.tests.front().is_crush) return merge_crush_campaign(dir, std::move(rep.plan));
  // An oedometer campaign too (app/oedometer_merge.hpp).
  if (!rep.plan.tests.empty() && rep.plan.tests.front().is_oedometer)
    return merge_oedometer_campaign(dir, std::move(rep.plan));
  std::string foreign;
  for (const auto& t : rep.plan.tests) {
    const std::string tdir = complete_unit_dir(dir, t, rep, foreign);
    if (tdir.empty()) continue;
    TestResult r;
    try {
      r = read_summary(tdir + "/summary.json");
    } catch (const std::exception& e) {
      rep.missing.emplace_back(t.name, std::string("incomplete: ") + e.what());
      continue;
    }
    // Which test it is comes from the plan.
    r.name = t.name;
    r.series = t.series;
    r.sigma3_mpa = t.sigma3_mpa;
    r.seed_index = t.seed_index;
    r.seed = t.seed;
    rep.results.push_back(std::move(r));
  }
  if (!foreign.empty())
    throw MergeError("refusing to merge " + dir + ": these test folders hold runs of another scenario or build" +
                     foreign + "\n(re-run those tests, or merge each campaign in its own folder)");
  // Each complete test's file hashes, before anything is written.
  json tests = json::array();
  for (const auto& r : rep.results)
    tests.push_back({{"name", r.name}, {"state_hash", r.state_hash}, {"steps", r.steps}, {"files", file_hashes(r, dir)}});
  std::string note;
  if (!rep.missing.empty()) {
    note = "> **incomplete campaign**: " + std::to_string(rep.missing.size()) + " of " +
           std::to_string(rep.plan.tests.size()) + " tests missing:";
    for (const auto& [name, why] : rep.missing) note += "\n> - " + name + ": " + why;
  }
  write_table3(rep.results, dir, rep.plan.quick, note);
  // The manifest: the plan's identity, each test's state hash and file hashes
  // (summary.json left out: it holds the wall time).
  json missing = json::array();
  for (const auto& [name, why] : rep.missing) missing.push_back({{"name", name}, {"why", why}});
  json j;
  j["scenario"] = rep.plan.scenario_name;
  j["quick"] = rep.plan.quick;
  j["scenario_hash"] = rep.plan.scenario_hash;
  j["layout_hash"] = rep.plan.layout_hash;
  j["breccia_version"] = rep.plan.version;
  j["planned"] = rep.plan.tests.size();
  j["complete"] = rep.results.size();
  j["tests"] = tests;
  j["missing"] = missing;
  j["table3_csv"] = hex64(InputFile(dir + "/table3.csv").hash());
  const std::string text = j.dump(2) + "\n";
  write_file_atomic(dir + "/manifest.json", {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
  return rep;
}

}  // namespace breccia
