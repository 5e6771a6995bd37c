#include "app/crush_merge.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/json_file.hpp"
#include "app/test_unit.hpp"
#include "format/file_io.hpp"
#include "format/safe_write.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace breccia {
namespace {

nlohmann::ordered_json jnum(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

std::string g(double v, const char* f = "%.6g") {
  if (!std::isfinite(v)) return "";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// A result file's hash; one that cannot be read (not a regular file) refuses the merge.
std::string file_hash(const std::string& path, const std::string& dir) {
  try {
    return hex64(InputFile(path).hash());
  } catch (const FileError& e) {
    throw MergeError(std::string("refusing to merge ") + dir + ": " + e.what());
  }
}

// One size's statistics over its rows (sorted by sigma).
CrushSize size_stats(std::span<CrushRow> rows) {
  CrushSize z;
  z.size_index = rows.front().size_index;
  z.diameter = rows.front().diameter;
  z.grains = static_cast<int>(rows.size());
  std::vector<double> sig;
  int broken = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    CrushRow& r = rows[k];
    r.survival = survival_probability(static_cast<int>(k) + 1, z.grains);
    sig.push_back(r.sigma);
    z.sigma_mean += r.sigma / z.grains;
    z.fragments_mean += static_cast<double>(r.fragments) / z.grains;
    z.splits += r.end != "max_displacement";
    z.tension_pct += r.tension;
    z.compression_pct += r.compression;
    z.shear_pct += r.shear;
    broken += r.tension + r.compression + r.shear;
  }
  for (const double s : sig) z.sigma_sd += (s - z.sigma_mean) * (s - z.sigma_mean);
  z.sigma_sd = z.grains > 1 ? std::sqrt(z.sigma_sd / (z.grains - 1)) : 0.0;
  for (double* p : {&z.tension_pct, &z.compression_pct, &z.shear_pct}) *p = broken ? 100.0 * *p / broken : 0.0;
  z.fit = fit_weibull(sig);
  return z;
}

}  // namespace

CrushRow read_crush_summary(const std::string& path) {
  const OrderedJson j = read_json_file(path, "summary");
  const JsonFields f(j, path);
  if (!f.has("test") || f.string("test") != "crush") throw std::runtime_error(path + " is not a crush's summary");
  CrushRow r;
  r.name = f.string("name");
  r.size_index = static_cast<int>(f.integer("size_index", 0, INT32_MAX));
  r.grain_index = static_cast<int>(f.integer("grain_index", 0, INT32_MAX));
  r.diameter = f.number("diameter_m", true);
  r.cells = static_cast<int>(f.integer("cells", 0, INT32_MAX));
  r.bonds = static_cast<int>(f.integer("bonds", 0, INT32_MAX));
  r.peak_force = f.number("peak_force_n_per_m", true);
  r.sigma = f.number("sigma_pa", true);
  r.strain_at_peak = f.number("strain_at_peak", true);
  r.first_break_force = f.number("first_break_force_n_per_m", true);
  r.end = f.string("end");
  r.fragments = static_cast<int>(f.integer("fragments", 0, INT32_MAX));
  r.largest_fraction = f.number("largest_fragment_area_fraction", true);
  const JsonFields b = f.sub("breaks");
  r.tension = static_cast<int>(b.integer("tension", 0, INT32_MAX));
  r.compression = static_cast<int>(b.integer("compression", 0, INT32_MAX));
  r.shear = static_cast<int>(b.integer("shear", 0, INT32_MAX));
  r.before_peak = static_cast<int>(f.integer("breaks_before_peak", 0, INT32_MAX));
  r.steps = f.integer("steps", 0, INT64_MAX);
  r.wall_seconds = f.number("wall_seconds", true);
  r.state_hash = f.string("state_hash");
  if (f.has("strength_law")) r.law_exponent = f.sub("strength_law").number("size_exponent", 0.0, 1e3);
  return r;
}

CrushSummary summarise_crush(std::vector<CrushRow> rows) {
  CrushSummary s;
  // Ties in sigma by name, so that the ranks do not depend on the input order.
  std::sort(rows.begin(), rows.end(), [](const CrushRow& a, const CrushRow& b) {
    if (a.size_index != b.size_index) return a.size_index < b.size_index;
    if (a.sigma != b.sigma) return a.sigma < b.sigma;
    return a.name < b.name;
  });
  std::vector<double> lnd, lns;
  int fitted = 0;
  for (std::size_t a = 0; a < rows.size();) {
    std::size_t b = a;
    while (b < rows.size() && rows[b].size_index == rows[a].size_index) ++b;
    CrushSize z = size_stats(std::span<CrushRow>(rows).subspan(a, b - a));
    if (z.fit.ok) {
      lnd.push_back(std::log(z.diameter));
      lns.push_back(std::log(z.fit.sigma0));
      s.m_mean += z.fit.m;
      ++fitted;
    }
    s.sizes.push_back(z);
    a = b;
  }
  if (fitted) s.m_mean /= fitted;
  // The strength law's k, when every grain has the same one.
  if (!rows.empty()) {
    s.law_exponent = rows.front().law_exponent;
    for (const CrushRow& r : rows)
      if (r.law_exponent != s.law_exponent) s.law_exponent = -1.0;
  }
  s.size_effect = fit_line(lnd, lns);
  s.rows = std::move(rows);
  return s;
}

namespace {

std::string crush_csv(const CrushSummary& s) {
  std::ostringstream c;
  c << "name,size_index,grain_index,diameter_m,cells,bonds,peak_force_n_per_m,sigma_pa,survival_probability,"
       "strain_at_peak,first_break_force_n_per_m,end,fragments,largest_fragment_area_fraction,breaks_tension,"
       "breaks_compression,breaks_shear,breaks_before_peak,steps,state_hash\n";
  for (const CrushRow& r : s.rows)
    c << r.name << ',' << r.size_index << ',' << r.grain_index << ',' << g(r.diameter, "%.9g") << ',' << r.cells
      << ',' << r.bonds << ',' << g(r.peak_force, "%.9g") << ',' << g(r.sigma, "%.9g") << ','
      << g(r.survival, "%.9g") << ',' << g(r.strain_at_peak) << ',' << g(r.first_break_force, "%.9g") << ','
      << r.end << ',' << r.fragments << ',' << g(r.largest_fraction) << ',' << r.tension << ',' << r.compression
      << ',' << r.shear << ',' << r.before_peak << ',' << r.steps << ',' << r.state_hash << '\n';
  return c.str();
}

std::string sizes_csv(const CrushSummary& s) {
  std::ostringstream c;
  c << "size_index,diameter_m,grains,splits,sigma_mean_pa,sigma_sd_pa,weibull_m,weibull_m_lo,weibull_m_hi,"
       "sigma0_pa,sigma0_lo_pa,sigma0_hi_pa,fragments_mean,breaks_tension_pct,breaks_compression_pct,"
       "breaks_shear_pct\n";
  for (const CrushSize& z : s.sizes) {
    const WeibullFit& f = z.fit;
    auto fit = [&](double v) { return f.ok ? g(v, "%.9g") : std::string(); };
    c << z.size_index << ',' << g(z.diameter, "%.9g") << ',' << z.grains << ',' << z.splits << ','
      << g(z.sigma_mean, "%.9g") << ',' << g(z.sigma_sd, "%.9g") << ',' << fit(f.m) << ',' << fit(f.m_lo) << ','
      << fit(f.m_hi) << ',' << fit(f.sigma0) << ',' << fit(f.sigma0_lo) << ',' << fit(f.sigma0_hi) << ','
      << g(z.fragments_mean) << ',' << g(z.tension_pct) << ',' << g(z.compression_pct) << ',' << g(z.shear_pct)
      << '\n';
  }
  return c.str();
}

std::string fit_json(const CrushSummary& s, bool quick) {
  nlohmann::ordered_json j;
  j["survival_probability"] = "1 - (i - 0.5) / n, i the rank of sigma among the n grains of a size (Hazen)";
  j["fit"] = "maximum likelihood, 2-parameter Weibull; 95 % intervals from the observed Fisher information, "
             "on log m and log sigma_0";
  j["quick"] = quick;
  auto sizes = nlohmann::ordered_json::array();
  for (const CrushSize& z : s.sizes)
    sizes.push_back({{"size_index", z.size_index}, {"diameter_m", z.diameter}, {"grains", z.grains},
                     {"splits", z.splits}, {"sigma_mean_pa", jnum(z.sigma_mean)}, {"sigma_sd_pa", jnum(z.sigma_sd)},
                     {"fit_ok", z.fit.ok}, {"weibull_m", z.fit.ok ? jnum(z.fit.m) : nullptr},
                     {"weibull_m_ci", {jnum(z.fit.ok ? z.fit.m_lo : NAN), jnum(z.fit.ok ? z.fit.m_hi : NAN)}},
                     {"sigma0_pa", z.fit.ok ? jnum(z.fit.sigma0) : nullptr},
                     {"sigma0_ci_pa", {jnum(z.fit.ok ? z.fit.sigma0_lo : NAN), jnum(z.fit.ok ? z.fit.sigma0_hi : NAN)}},
                     {"fragments_mean", jnum(z.fragments_mean)}});
  j["sizes"] = sizes;
  const LineFit& l = s.size_effect;
  j["size_effect"] = {{"slope_ln_sigma0_ln_d", l.ok ? jnum(l.slope) : nullptr},
                      {"slope_se", l.ok && l.n >= 3 ? jnum(l.se_slope) : nullptr},
                      {"sizes", l.n},
                      {"weakest_link_slope", s.m_mean > 0.0 ? jnum(-2.0 / s.m_mean) : nullptr},
                      {"strength_law_slope", s.law_exponent >= 0.0 ? jnum(-s.law_exponent) : nullptr},
                      {"m_mean", s.m_mean > 0.0 ? jnum(s.m_mean) : nullptr}};
  return j.dump(2) + "\n";
}

std::string crush_md(const CrushSummary& s, bool quick, const std::string& note) {
  std::ostringstream md;
  md << "# Single-grain crushing: strengths, Weibull fits and the size effect\n\n"
        "sigma = F / d: the peak platen force per metre of thickness over the grain's equivalent diameter (Pa).\n"
        "Survival probability P_s = 1 - (i - 0.5) / n (i the rank of sigma among the n grains of a size);\n"
        "Weibull fit P_s = exp(-(sigma / sigma_0)^m) by maximum likelihood, 95 % intervals from the observed\n"
        "Fisher information (docs/model.md section 9).\n\n";
  if (!note.empty()) md << note << "\n\n";
  if (quick) md << "> **--quick run**: at most 8 grains of each size. A smoke test, not a fit to quote.\n\n";
  md << "| d (m) | grains | splits | sigma mean +- sd (MPa) | m [95 % CI] | sigma_0 (MPa) [95 % CI] | fragments | "
        "tension / compression / shear (%) |\n|---|---|---|---|---|---|---|---|\n";
  for (const CrushSize& z : s.sizes) {
    const WeibullFit& f = z.fit;
    md << "| " << g(z.diameter, "%g") << " | " << z.grains << " | " << z.splits << " | "
       << g(z.sigma_mean / 1e6, "%.4g") << " +- " << g(z.sigma_sd / 1e6, "%.2g") << " | "
       << (f.ok ? g(f.m, "%.2f") + " [" + g(f.m_lo, "%.2f") + ", " + g(f.m_hi, "%.2f") + "]" : "-") << " | "
       << (f.ok ? g(f.sigma0 / 1e6, "%.4g") + " [" + g(f.sigma0_lo / 1e6, "%.4g") + ", " +
                      g(f.sigma0_hi / 1e6, "%.4g") + "]"
                : "-")
       << " | " << g(z.fragments_mean, "%.1f") << " | " << g(z.tension_pct, "%.0f") << " / "
       << g(z.compression_pct, "%.0f") << " / " << g(z.shear_pct, "%.0f") << " |\n";
  }
  const LineFit& l = s.size_effect;
  md << "\n**Size effect**: ";
  if (l.ok)
    md << "slope of ln sigma_0 against ln d = " << g(l.slope, "%.3f")
       << (l.n >= 3 ? " +- " + g(l.se_slope, "%.3f") : std::string()) << " over " << l.n
       << " sizes; the 2D weakest link with the mean m = " << g(s.m_mean, "%.2f") << " predicts -2/m = "
       << g(-2.0 / s.m_mean, "%.3f")
       << (s.law_exponent >= 0.0 ? "; the bonds' strength law scales their median as d^-k, -k = " +
                                       g(-s.law_exponent, "%.3f")
                                 : std::string("; the bonds' strengths are uniform (no law)"))
       << ".\n";
  else
    md << "needs Weibull fits at two sizes or more.\n";
  return md.str();
}

}  // namespace

void write_crush_tables(const CrushSummary& s, const std::string& dir, bool quick, const std::string& note) {
  write_text_atomic(dir + "/crush.csv", crush_csv(s));
  write_text_atomic(dir + "/crush_sizes.csv", sizes_csv(s));
  write_text_atomic(dir + "/crush_fit.json", fit_json(s, quick));
  write_text_atomic(dir + "/crush.md", crush_md(s, quick, note));
}

MergeReport merge_crush_campaign(const std::string& dir, Plan plan) {
  MergeReport rep;
  rep.plan = std::move(plan);
  std::string foreign;
  std::vector<CrushRow> rows;
  for (const auto& t : rep.plan.tests) {
    const std::string tdir = complete_unit_dir(dir, t, rep, foreign);
    if (tdir.empty()) continue;
    try {
      rows.push_back(read_crush_summary(tdir + "/summary.json"));
    } catch (const std::exception& e) {
      rep.missing.emplace_back(t.name, std::string("incomplete: ") + e.what());
      continue;
    }
    const CrushRow& c = rows.back();
    TestResult r;
    r.crush = true;
    r.name = t.name;
    r.series = t.series;
    r.seed_index = t.seed_index;
    r.seed = t.seed;
    r.size_index = c.size_index;
    r.diameter = c.diameter;
    r.peak_force = c.peak_force;
    r.crush_sigma = c.sigma;
    r.fragments = c.fragments;
    r.steps = c.steps;
    r.wall_seconds = c.wall_seconds;
    r.state_hash = c.state_hash;
    r.dir = tdir;
    rep.results.push_back(std::move(r));
  }
  if (!foreign.empty())
    throw MergeError("refusing to merge " + dir + ": these test folders hold runs of another scenario or build" +
                     foreign + "\n(re-run those tests, or merge each campaign in its own folder)");
  std::string note;
  if (!rep.missing.empty()) {
    note = "> **incomplete campaign**: " + std::to_string(rep.missing.size()) + " of " +
           std::to_string(rep.plan.tests.size()) + " grains missing:";
    for (const auto& [name, why] : rep.missing) note += "\n> - " + name + ": " + why;
  }
  write_crush_tables(summarise_crush(std::move(rows)), dir, rep.plan.quick, note);
  json tests = json::array();
  std::error_code ec;
  for (const auto& r : rep.results) {
    json files = json::object();
    for (const char* f : {"curve.csv", "breaks.csv", "final.brc"})
      if (fs::exists(r.dir + "/" + f, ec)) files[f] = file_hash(r.dir + "/" + f, dir);
    tests.push_back({{"name", r.name}, {"state_hash", r.state_hash}, {"steps", r.steps}, {"files", files}});
  }
  json missing = json::array();
  for (const auto& [name, why] : rep.missing) missing.push_back({{"name", name}, {"why", why}});
  json j;
  j["scenario"] = rep.plan.scenario_name;
  j["test"] = "crush";
  j["quick"] = rep.plan.quick;
  j["scenario_hash"] = rep.plan.scenario_hash;
  j["layout_hash"] = rep.plan.layout_hash;
  j["breccia_version"] = rep.plan.version;
  j["planned"] = rep.plan.tests.size();
  j["complete"] = rep.results.size();
  j["tests"] = tests;
  j["missing"] = missing;
  j["crush_csv"] = file_hash(dir + "/crush.csv", dir);
  write_text_atomic(dir + "/manifest.json", j.dump(2) + "\n");
  return rep;
}

}  // namespace breccia
