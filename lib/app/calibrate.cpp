#include "app/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <xxhash.h>

#include "app/merge.hpp"
#include "app/plan.hpp"
#include "format/file_io.hpp"
#include "format/safe_write.hpp"
#include "format/state_hash.hpp"

namespace fs = std::filesystem;

namespace breccia {
namespace {

using nlohmann::json;

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

// A trial value as the text it has in the scenario (the scenario parses this
// text, so the run and calibrated.toml see the same double).
std::string value_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  std::string s = b;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string text_hash(const std::string& s) { return hash_hex(XXH3_64bits(s.data(), s.size())); }

double mean_phi(const std::vector<TestResult>& r, char series, double s3) {
  double sum = 0.0;
  int n = 0;
  for (const auto& t : r) {
    if (t.series != series || std::fabs(t.sigma3_mpa - s3) > 1e-9) continue;
    if (!t.error.empty()) throw std::runtime_error("calibration test " + t.name + " failed: " + t.error);
    sum += t.phi_peak_deg;
    ++n;
  }
  if (n == 0) throw std::runtime_error("calibration: no test of series " + std::string(series_name(series)));
  return sum / n;
}

json test_json(const TestResult& t) {
  return {{"name", t.name},
          {"series", series_name(t.series)},
          {"sigma3_mpa", t.sigma3_mpa},
          {"seed", t.seed},
          {"phi_peak_deg", t.phi_peak_deg},
          {"axial_strain_at_peak", t.axial_strain_at_peak},
          {"bonds_broken_pct", t.bonds_broken_pct},
          {"steps", t.steps},
          {"wall_seconds", t.wall_seconds},
          {"state_hash", t.state_hash}};
}

TestResult test_from_json(const json& j) {
  TestResult t;
  t.name = j.at("name").get<std::string>();
  t.series = series_code(j.at("series").get<std::string>());
  t.sigma3_mpa = j.at("sigma3_mpa").get<double>();
  t.seed = j.at("seed").get<std::uint64_t>();
  t.phi_peak_deg = j.at("phi_peak_deg").get<double>();
  t.axial_strain_at_peak = j.at("axial_strain_at_peak").get<double>();
  t.bonds_broken_pct = j.at("bonds_broken_pct").get<double>();
  t.steps = j.at("steps").get<std::int64_t>();
  t.wall_seconds = j.at("wall_seconds").get<double>();
  t.state_hash = j.at("state_hash").get<std::string>();
  return t;
}

struct Cache {
  // Key: parameter, value text, hash of the evaluated scenario text.
  std::vector<std::tuple<std::string, std::string, std::string, CalibrationEval>> items;
};

Cache read_cache(const std::string& path) {
  Cache c;
  std::error_code ec;
  if (!fs::exists(path, ec) && !fs::is_symlink(path, ec)) return c;
  json j;
  try {
    j = json::parse(read_text_file(path, kMaxJsonBytes, "calibration cache"));
    for (const auto& e : j.at("evaluations")) {
      CalibrationEval ev;
      ev.parameter = e.at("parameter").get<std::string>();
      ev.value = e.at("value").get<double>();
      ev.response = e.at("response_deg").get<double>();
      for (const auto& t : e.at("tests")) ev.tests.push_back(test_from_json(t));
      ev.reused = true;
      c.items.emplace_back(ev.parameter, e.at("value_text").get<std::string>(),
                           e.at("scenario_hash").get<std::string>(), ev);
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot resume from it (" + e.what() +
                             "); move it away to start the calibration afresh");
  }
  return c;
}

}  // namespace

std::string set_scenario_key(const std::string& toml, const std::string& table, const std::string& key,
                             const std::string& value) {
  std::vector<std::string> lines;
  {
    std::istringstream is(toml);
    for (std::string l; std::getline(is, l);) lines.push_back(l);
  }
  const std::string header = "[" + table + "]";
  std::size_t start = lines.size();
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const std::string t = trim(lines[k].substr(0, lines[k].find('#')));
    if (t == header) start = k;
  }
  const std::string set = key + " = " + value;
  if (start == lines.size()) {
    lines.push_back("");
    lines.push_back(header);
    lines.push_back(set);
  } else {
    std::size_t k = start + 1;
    bool done = false;
    for (; k < lines.size(); ++k) {
      const std::string t = trim(lines[k].substr(0, lines[k].find('#')));
      if (!t.empty() && t[0] == '[') break;
      const auto eq = t.find('=');
      if (eq != std::string::npos && trim(t.substr(0, eq)) == key) {
        // Keep the line's comment: it says what the number is.
        const auto hash = lines[k].find('#');
        lines[k] = set + (hash == std::string::npos ? "" : "   " + lines[k].substr(hash));
        done = true;
        break;
      }
    }
    if (!done) lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(start + 1), set);
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

namespace {
// plan_only: the evaluation needs a batch of tests that is not complete yet.
struct PendingBatch {
  std::string dir;
  std::size_t tests = 0;
};
}  // namespace

std::vector<CalibrationStage> default_calibration_stages() {
  CalibrationStage sk;
  sk.parameter = "contact_stiffness_scale";
  sk.table = "material";
  sk.response = "series A: phi(lowest sigma3) - phi(highest sigma3), deg";
  sk.target = 37.6 - 33.4;
  sk.tolerance = 0.5;
  sk.lo = 2.0;
  sk.hi = 128.0;
  // The study (docs/validation.md) found B's weakening controlled by the
  // grains' stiffness (lambda), not by how many bonds break: lambda is the
  // candidate second fit, tried and not adopted (no defensible value reaches
  // the target), so the calibrated campaign keeps one fitted number.
  CalibrationStage al;
  al.parameter = "lambda";
  al.table = "series.B";
  al.response = "series B at 1 MPa: phi, deg";
  al.target = 27.4;
  al.tolerance = 1.0;
  al.lo = 0.1;
  al.hi = 4.0;
  return {sk, al};
}

CalibrationReport calibrate(const std::string& toml, const std::string& origin, bool quick,
                            const CalibrationOptions& opt) {
  CalibrationReport rep;
  const auto stages = opt.stages.empty() ? default_calibration_stages() : opt.stages;
  fs::create_directories(opt.out_dir);
  const std::string json_path = opt.out_dir + "/calibration.json";
  Cache cache = read_cache(json_path);
  std::string text = toml;
  auto log = [&](const std::string& s) {
    if (opt.log) opt.log(s);
  };

  auto write_json = [&] {
    json j;
    j["scenario"] = origin;
    j["quick"] = quick;
    j["seeds"] = opt.seeds;
    j["method"] = "Illinois false position in log(parameter) on a bracket whose ends straddle the target";
    json st = json::array();
    for (const auto& o : rep.outcomes)
      st.push_back({{"parameter", o.parameter}, {"value", o.value}, {"response_deg", o.response},
                    {"target_deg", o.target}, {"tolerance_deg", o.tolerance}, {"converged", o.converged},
                    {"bracketed", o.bracketed}, {"monotone_over_runs", o.monotone}, {"note", o.note}});
    j["stages"] = st;
    json ev = json::array();
    for (const auto& e : rep.evals) {
      json t = json::array();
      for (const auto& x : e.tests) t.push_back(test_json(x));
      const std::string vt = value_text(e.value);
      std::string sh;
      for (const auto& [p, v, h, c] : cache.items)
        if (p == e.parameter && v == vt) sh = h;
      ev.push_back({{"parameter", e.parameter}, {"value", e.value}, {"value_text", vt}, {"scenario_hash", sh},
                    {"response_deg", e.response}, {"reused", e.reused}, {"tests", t}});
    }
    j["evaluations"] = ev;
    write_text_atomic(json_path, j.dump(2) + "\n");
  };

  try {
  for (const CalibrationStage& stage : stages) {
    if (!stage.run) continue;
    CalibrationOutcome out;
    out.parameter = stage.parameter;
    out.target = stage.target;
    out.tolerance = stage.tolerance;
    std::vector<std::pair<double, double>> points;  // (value, response)

    auto evaluate = [&](double value) -> double {
      const std::string vt = value_text(value);
      const std::string trial = set_scenario_key(text, stage.table, stage.parameter, vt);
      const std::string th = text_hash(trial);
      for (auto& [p, v, h, c] : cache.items)
        if (p == stage.parameter && v == vt && h == th) {
          rep.evals.push_back(c);
          points.emplace_back(c.value, c.response);
          log(stage.parameter + " = " + vt + ": response " + std::to_string(c.response) + " deg (reused)");
          return c.response;
        }
      Scenario sc = parse_scenario(trial, origin + " with " + stage.parameter + " = " + vt);
      if (quick) sc = quick_scenario(sc);
      if (opt.seeds > 0) sc.seeds = opt.seeds;
      double lo3 = *std::min_element(sc.sigma3_mpa.begin(), sc.sigma3_mpa.end());
      double hi3 = *std::max_element(sc.sigma3_mpa.begin(), sc.sigma3_mpa.end());
      if (stage.table == "material") {
        if (lo3 == hi3) throw std::runtime_error("calibrating s_k needs two confining pressures in the campaign");
        sc.series = {'A'};
        sc.sigma3_mpa = {lo3, hi3};
      } else {
        sc.series = {'B'};
        sc.sigma3_mpa = {1.0};
      }
      CampaignOptions co;
      co.out_dir = opt.out_dir + "/runs/" + stage.parameter + "_" + vt;
      co.jobs = opt.jobs;
      co.threads = opt.threads;
      co.progress = opt.progress;
      CalibrationEval ev;
      ev.parameter = stage.parameter;
      ev.value = std::stod(vt);
      if (opt.plan_only || opt.reuse_complete) {
        // A batch run elsewhere (Snakemake, SLURM): merged when complete.
        const Plan plan = make_plan(sc);
        bool complete = false, same = false;
        if (fs::exists(co.out_dir + "/plan.json")) {
          // The same batch: the same tests, spec for spec.
          const Plan old = read_plan(co.out_dir);
          same = old.tests.size() == plan.tests.size() &&
                 std::equal(old.tests.begin(), old.tests.end(), plan.tests.begin(),
                            [](const PlannedTest& x, const PlannedTest& y) { return x.spec_hash == y.spec_hash; });
          if (same) {
            MergeReport m = merge_campaign(co.out_dir);
            complete = m.missing.empty() && m.results.size() == plan.tests.size();
            if (complete) ev.tests = std::move(m.results);
          }
        }
        if (!complete && opt.plan_only) {
          if (!same) write_plan(plan, co.out_dir, true);
          throw PendingBatch{co.out_dir, plan.tests.size()};
        }
        if (!complete) ev.tests = run_campaign(sc, co);
      } else {
        ev.tests = run_campaign(sc, co);
      }
      ev.response = stage.table == "material" ? mean_phi(ev.tests, 'A', lo3) - mean_phi(ev.tests, 'A', hi3)
                                              : mean_phi(ev.tests, 'B', 1.0);
      cache.items.emplace_back(stage.parameter, vt, th, ev);
      rep.evals.push_back(ev);
      points.emplace_back(ev.value, ev.response);
      write_json();
      log(stage.parameter + " = " + vt + ": response " + std::to_string(ev.response) + " deg (target " +
          std::to_string(stage.target) + ")");
      return ev.response;
    };

    double lo = stage.lo, hi = stage.hi;
    const double flo = evaluate(lo) - stage.target, fhi = evaluate(hi) - stage.target;
    int evals = 2;
    out.bracketed = (flo <= 0.0) != (fhi <= 0.0);
    double best_v = std::fabs(flo) < std::fabs(fhi) ? lo : hi;
    double best_f = std::fabs(flo) < std::fabs(fhi) ? flo : fhi;
    if (!out.bracketed) {
      out.note = "not bracketed: the response is " + std::to_string(flo + stage.target) + " deg at " +
                 value_text(lo) + " and " + std::to_string(fhi + stage.target) + " deg at " + value_text(hi) +
                 ", both on one side of the target; the parameter cannot reach it in this bracket";
    } else {
      // Illinois false position in log(parameter): the secant point of the
      // bracket, kept 10 % inside it; an end kept twice has its residual
      // halved, so the bracket shrinks from both sides.
      double f_lo = flo, f_hi = fhi;
      int kept = 0;
      while (std::fabs(best_f) > stage.tolerance && evals < opt.max_evals) {
        const double a = std::log(lo), b = std::log(hi);
        double x = a - f_lo * (b - a) / (f_hi - f_lo);
        x = std::clamp(x, a + 0.1 * (b - a), b - 0.1 * (b - a));
        const double mid = std::exp(x);
        const double fm = evaluate(mid) - stage.target;
        ++evals;
        if (std::fabs(fm) < std::fabs(best_f)) {
          best_f = fm;
          best_v = std::stod(value_text(mid));
        }
        if ((fm <= 0.0) == (f_lo <= 0.0)) {
          lo = mid;
          f_lo = fm;
          if (kept == 1) f_hi *= 0.5;
          kept = 1;
        } else {
          hi = mid;
          f_hi = fm;
          if (kept == -1) f_lo *= 0.5;
          kept = -1;
        }
      }
      out.converged = std::fabs(best_f) <= stage.tolerance;
      out.note = out.converged ? "converged within the tolerance"
                               : "stopped after " + std::to_string(evals) + " evaluations (max_evals) outside the tolerance";
    }
    std::sort(points.begin(), points.end());
    bool up = true, down = true;
    for (std::size_t k = 1; k < points.size(); ++k) {
      up = up && points[k].second >= points[k - 1].second;
      down = down && points[k].second <= points[k - 1].second;
    }
    out.monotone = up || down;
    out.value = best_v;
    out.response = best_f + stage.target;
    // Only a bracketed fit moves the parameter; otherwise the scenario keeps
    // its own value and the gap stays visible.
    if (out.bracketed) text = set_scenario_key(text, stage.table, stage.parameter, value_text(best_v));
    rep.outcomes.push_back(out);
    write_json();
  }
  } catch (const PendingBatch& p) {
    // plan_only: what is known so far is in calibration.json; the batch waits.
    write_json();
    rep.pending_dir = p.dir;
    rep.pending_tests = p.tests;
    return rep;
  }
  rep.scenario_text = text;
  const std::string ready = opt.out_dir + "/calibrated.toml";
  write_text_atomic(ready, "# Written by `breccia calibrate` from " + origin + (quick ? " (--quick)" : "") +
                               ": the fitted values are in place; calibration.json beside it has every run it "
                               "made.\n" + text);
  write_json();
  return rep;
}

}  // namespace breccia
