#include "app/merge.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "format/file_io.hpp"
#include "app/path_name.hpp"
#include "app/table3.hpp"
#include "app/test_unit.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace breccia {
namespace {

// JSON null (written for NaN) reads back as NaN.
double num(const json& j, const char* key) {
  const auto it = j.find(key);
  return it == j.end() || it->is_null() ? std::nan("") : it->get<double>();
}

std::string file_hash(const std::string& path) {
  const auto bytes = read_file(path);
  return hex64(xxh3(bytes));
}

}  // namespace

TestResult read_summary(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  TestResult r;
  try {
    const json j = json::parse(f);
    r.name = j.at("name").get<std::string>();
    r.series = series_code(j.at("series").get<std::string>());
    r.sigma3_mpa = num(j, "sigma3_mpa");
    r.seed_index = j.at("seed_index").get<int>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.phi_peak_deg = num(j, "phi_peak_deg");
    r.axial_strain_at_peak = num(j, "axial_strain_at_peak");
    r.phi_residual_deg = num(j, "phi_residual_deg");
    if (const auto p = j.find("peak_reached"); p != j.end() && !p->is_null()) r.peak_reached = p->get<bool>();
    r.bonds_broken_pct = num(j, "bonds_broken_pct");
    r.bonds_broken_pct_third = num(j, "bonds_broken_pct_at_third_of_strain");
    r.particles_broken_pct = num(j, "particles_broken_pct");
    const json& b = j.at("breaks");
    r.breaks_tension = b.at("tension").get<int>();
    r.breaks_compression = b.at("compression").get<int>();
    r.breaks_shear = b.at("shear").get<int>();
    r.volumetric_strain_final = num(j, "volumetric_strain_final");
    r.max_dilation = num(j, "max_dilation");
    r.z_initial = num(j, "z_initial");
    r.z_final = num(j, "z_final");
    r.marsal_bg = num(j, "marsal_bg_pct");
    r.hardin_br = num(j, "hardin_br");
    r.max_overlap_rel = num(j, "max_overlap_rel");
    const json& l = j.at("lateral_stress_error");
    r.lateral_error_max = num(l, "max");
    r.lateral_error_mean = num(l, "mean");
    r.lateral_error_at_peak = num(l, "at_peak");
    const json& c = j.at("calibration");
    r.stiffness_scale = num(c, "contact_stiffness_scale");
    r.strength_scale = num(c, "strength_scale");
    r.dt = num(c, "dt_s");
    r.damp_t = num(c, "damping_translational_per_s");
    r.damp_r = num(c, "damping_rotational_per_s");
    r.damping_stress_ratio = num(c, "damping_stress_over_sigma3");
    r.bodies = j.at("bodies").get<int>();
    r.bonds = j.at("bonds").get<int>();
    r.breaks = j.at("breaks_total").get<int>();
    r.steps = j.at("steps").get<std::int64_t>();
    r.compaction_steps = j.at("compaction_steps").get<std::int64_t>();
    r.compaction_converged = j.at("compaction_converged").get<bool>();
    r.wall_seconds = num(j, "wall_seconds");
    r.state_hash = j.at("state_hash").get<std::string>();
    r.warning = j.value("warning", "");
    r.error = j.value("error", "");
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  r.dir = fs::path(path).parent_path().string();
  return r;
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
  std::string foreign;
  for (const auto& t : rep.plan.tests) {
    const std::string tdir = path_in(dir, t.name, "test name");
    const UnitStatus st = unit_status(t, tdir);
    if (st.state == UnitState::foreign) {
      foreign += "\n  " + t.name + ": " + st.reason;
      continue;
    }
    if (st.state == UnitState::missing) {
      rep.missing.emplace_back(t.name, st.reason);
      continue;
    }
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
  std::string note;
  if (!rep.missing.empty()) {
    note = "> **incomplete campaign**: " + std::to_string(rep.missing.size()) + " of " +
           std::to_string(rep.plan.tests.size()) + " tests missing:";
    for (const auto& [name, why] : rep.missing) note += "\n> - " + name + ": " + why;
  }
  write_table3(rep.results, dir, rep.plan.quick, note);
  // The manifest: the plan's identity, each test's state hash and file hashes
  // (summary.json left out: it holds the wall time).
  json tests = json::array();
  for (const auto& r : rep.results) {
    json files = json::object();
    for (const char* f : {"curves.csv", "breaks.csv", "final.brc", "peak.brc"})
      if (fs::exists(r.dir + "/" + f, ec)) files[f] = file_hash(r.dir + "/" + f);
    tests.push_back({{"name", r.name}, {"state_hash", r.state_hash}, {"steps", r.steps}, {"files", files}});
  }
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
  j["table3_csv"] = file_hash(dir + "/table3.csv");
  const std::string text = j.dump(2) + "\n";
  write_file_atomic(dir + "/manifest.json", {reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
  return rep;
}

}  // namespace breccia
