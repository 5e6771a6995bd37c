#include "app/test_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "format/file_io.hpp"

namespace breccia {

namespace {
// Kept as a list of (name, member) pairs so save and load cannot drift apart.
template <class F>
void each_number(TestTracker& t, F&& f) {
  f("best_sin_phi", t.best_sin_phi);
  f("sum_residual", t.sum_residual);
  f("max_dilation", t.max_dilation);
  f("last_volumetric", t.last_volumetric);
  f("lateral_sum", t.lateral_sum);
  f("lateral_error_max", t.lateral_error_max);
  f("lateral_error_at_peak", t.lateral_error_at_peak);
  f("axial_strain_at_peak", t.axial_strain_at_peak);
  f("damping_stress_ratio", t.damping_stress_ratio);
  f("bonds_broken_pct_third", t.bonds_broken_pct_third);
  f("z_initial", t.z_initial);
  f("z_final", t.z_final);
  f("wall_seconds", t.wall_seconds);
}
}  // namespace

bool track_shear_row(TestTracker& t, const Sample& row, const ShearRowSpec& c) {
  const SampleGeometry& g = row.geom;
  if (t.first_shear) {
    t.z_initial = row.z;
    t.first_shear = false;
  }
  const double e = g.axial_strain;
  const double lat = std::fabs(g.sxx_boundary - c.sigma3) / c.sigma3;
  if (t.first_row_done) {
    t.lateral_error_max = std::max(t.lateral_error_max, lat);
    t.lateral_sum += lat;
    ++t.lateral_n;
  } else {
    // Height at the start of shearing, for the damping-stress estimate.
    t.damping_stress_ratio = c.damping_stress_ratio(g.height);
    t.first_row_done = true;
  }
  if (e <= c.final_strain / 3.0) t.bonds_broken_pct_third = row.bonds_broken_pct;
  // Compression peaks only: with stiff contacts the first samples of
  // shearing can have the lateral stress above the axial one.
  bool peak = false;
  if (g.syy_boundary > g.sxx_boundary && row.sin_phi_boundary > t.best_sin_phi) {
    t.best_sin_phi = row.sin_phi_boundary;
    t.lateral_error_at_peak = lat;
    t.axial_strain_at_peak = e;
    peak = true;
  }
  if (e >= 0.9 * c.final_strain) {
    t.sum_residual += row.sin_phi_boundary;
    ++t.n_residual;
  }
  t.max_dilation = std::min(t.max_dilation, g.volumetric_strain);
  t.last_volumetric = g.volumetric_strain;
  t.z_final = row.z;
  return peak;
}

std::string tracker_path(const std::string& checkpoint_path) {
  std::filesystem::path p(checkpoint_path);
  return p.replace_extension(".json").string();
}

void save_tracker(const std::string& path, const TestTracker& t0) {
  TestTracker t = t0;
  nlohmann::json j;
  j["format"] = "breccia test tracker 1";
  j["step"] = t.step;
  each_number(t, [&](const char* k, double& v) { j[k] = v; });
  j["n_residual"] = t.n_residual;
  j["lateral_n"] = t.lateral_n;
  j["first_shear"] = t.first_shear;
  j["first_row_done"] = t.first_row_done;
  j["compaction_steps"] = t.compaction_steps;
  j["compaction_converged"] = t.compaction_converged;
  j["warning"] = t.warning;
  j["max_overlap_rel"] = t.max_overlap_rel;
  j["grading_before"] = {{"sizes", t.before.sizes}, {"percent_passing", t.before.percent_passing}};
  const std::string s = j.dump(1) + "\n";
  write_file_atomic(path, {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
}

TestTracker load_tracker(const std::string& path) {
  const auto bytes = read_file(path, kMaxJsonBytes, "test tracker");
  TestTracker t;
  try {
    const auto j = nlohmann::json::parse(bytes.begin(), bytes.end());
    if (j.at("format") != "breccia test tracker 1") throw FileError("not a breccia test tracker");
    t.step = j.at("step").get<std::int64_t>();
    each_number(t, [&](const char* k, double& v) { v = j.at(k).get<double>(); });
    t.n_residual = j.at("n_residual").get<int>();
    t.lateral_n = j.at("lateral_n").get<int>();
    t.first_shear = j.at("first_shear").get<bool>();
    t.first_row_done = j.at("first_row_done").get<bool>();
    t.compaction_steps = j.at("compaction_steps").get<std::int64_t>();
    t.compaction_converged = j.at("compaction_converged").get<bool>();
    t.warning = j.at("warning").get<std::string>();
    // (absent from the trackers of earlier builds: from here on, then)
    t.max_overlap_rel = j.value("max_overlap_rel", 0.0);
    t.before.sizes = j.at("grading_before").at("sizes").get<std::vector<double>>();
    t.before.percent_passing = j.at("grading_before").at("percent_passing").get<std::vector<double>>();
  } catch (const nlohmann::json::exception& e) {
    throw FileError(path + ": malformed test tracker: " + e.what());
  } catch (const FileError& e) {
    throw e.with_prefix(path + ": ");
  }
  return t;
}

ResumePoint load_resume_point(const std::string& checkpoint_path, int threads) {
  ResumePoint r{load_checkpoint(checkpoint_path), load_tracker(tracker_path(checkpoint_path))};
  if (r.tracker.step != r.checkpoint.world.step)
    throw std::runtime_error(tracker_path(checkpoint_path) + " is of step " + std::to_string(r.tracker.step) + ", " +
                             checkpoint_path + " of step " + std::to_string(r.checkpoint.world.step) +
                             ": not a pair written together");
  if (threads > 0) r.checkpoint.world.config.threads = threads;
  return r;
}

}  // namespace breccia
