#include "app/table3.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include "format/file_io.hpp"
#include "format/safe_write.hpp"

namespace breccia {
namespace {

// The footnote of a mark ">=" in a Markdown table.
constexpr const char* kStillRisingNote =
    ">= : a lower bound, not a peak. In the samples counted as still rising the largest sin(phi_mob) was the end "
    "row's: shearing stopped before a peak (table3.csv: peak_reached = 0), so their phi is a lower bound of the "
    "peak, and so is a mean over them.";

// A number for a CSV cell; empty when there is none (NaN: docs/outputs.md).
std::string cell(double v, const char* f) {
  if (!std::isfinite(v)) return {};
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

std::vector<SeedStats> seed_stats(const std::vector<TestResult>& results) {
  std::vector<SeedStats> out;
  for (const auto& r : results) {
    if (!r.error.empty()) continue;
    auto it = std::find_if(out.begin(), out.end(), [&](const SeedStats& s) {
      return s.series == r.series && s.sigma3_mpa == r.sigma3_mpa;
    });
    if (it == out.end()) {
      out.push_back({r.series, r.sigma3_mpa});
      it = out.end() - 1;
    }
    ++it->n;
    if (r.peak_reached && !*r.peak_reached) ++it->still_rising;
    it->phi_mean += r.phi_peak_deg;
    it->strain_mean += r.axial_strain_at_peak;
    it->broken_mean += r.bonds_broken_pct;
  }
  for (auto& s : out) {
    const double n = s.n;
    s.phi_mean /= n;
    s.strain_mean /= n;
    s.broken_mean /= n;
    double v = 0.0, vb = 0.0;
    for (const auto& r : results)
      if (r.error.empty() && r.series == s.series && r.sigma3_mpa == s.sigma3_mpa) {
        v += (r.phi_peak_deg - s.phi_mean) * (r.phi_peak_deg - s.phi_mean);
        vb += (r.bonds_broken_pct - s.broken_mean) * (r.bonds_broken_pct - s.broken_mean);
      }
    s.phi_sd = s.n > 1 ? std::sqrt(v / (n - 1.0)) : 0.0;
    s.broken_sd = s.n > 1 ? std::sqrt(vb / (n - 1.0)) : 0.0;
  }
  return out;
}

void write_table3(const std::vector<TestResult>& results, const std::string& out_dir, bool quick,
                  const std::string& note) {
  // Built in memory, written whole (format/safe_write.hpp): a full disk leaves no
  // half-written table.
  std::ostringstream csv, md;
  csv << "series,sigma3_mpa,seed_index,seed,phi_peak_deg,axial_strain_at_peak,peak_reached,phi_residual_deg,"
         "paper_phi_deg,"
         "bonds_broken_pct,particles_broken_pct,volumetric_strain_final,max_overlap_rel,contact_stiffness_scale,"
         "strength_scale,lateral_stress_error_mean,lateral_stress_error_at_peak,state_hash\n";
  md << "# Table 3: internal friction angle, breccia beside the paper\n\n"
        "Peak friction angle phi = asin(max sin(phi_mob)) over the compression peaks of shearing, from\n"
        "the boundary stresses; residual = mean over the last 10 % of the axial strain. Paper: Seyedi\n"
        "Hosseininia and Mirghasemi, \"Effect of confining pressure on particle breakage of assemblies of\n"
        "simulated angular particles using DEM\", Table 3 (docs/references.md).\n\n";
  if (!note.empty()) md << note << "\n\n";
  if (quick)
    md << "> **--quick run**: at most 60 grains, 4x the strain rate, 5 % axial strain, bond strengths x 0.05.\n"
          "> A smoke test of the pipeline, not the paper's numbers.\n\n";
  const auto stats = seed_stats(results);
  const bool seeds = std::any_of(stats.begin(), stats.end(), [](const SeedStats& s) { return s.n > 1; });
  md << "| series | sigma_3 (MPa) | phi peak (deg) | paper (deg) | difference (deg) | strain at peak | "
        "bonds broken (%) | samples |\n|---|---|---|---|---|---|---|---|\n";
  char buf[640];
  auto fmt_pm = [&](double m, double sd, int n, const char* f) {
    char b[64];
    std::snprintf(b, sizeof b, f, m);
    std::string t = b;
    if (n > 1) {
      std::snprintf(b, sizeof b, f, sd);
      t += std::string(" +- ") + b;
    }
    return t;
  };
  int rising_tests = 0;
  for (const auto& s : stats) {
    const double p = paper_phi_deg(s.series, s.sigma3_mpa);
    char pp[32] = "-", dd[32] = "-";
    if (std::isfinite(p)) {
      std::snprintf(pp, sizeof pp, "%.1f", p);
      std::snprintf(dd, sizeof dd, "%+.1f", s.phi_mean - p);
    }
    // A mean over samples some of which had not peaked is a lower bound too.
    const std::string phi = (s.still_rising ? ">= " : "") + fmt_pm(s.phi_mean, s.phi_sd, s.n, "%.1f");
    const std::string n = std::to_string(s.n) +
                          (s.still_rising ? " (" + std::to_string(s.still_rising) + " still rising)" : "");
    rising_tests += s.still_rising ? 1 : 0;
    std::snprintf(buf, sizeof buf, "| %s | %g | %s | %s | %s | %.3f | %s | %s |\n", series_name(s.series),
                  s.sigma3_mpa, phi.c_str(), pp, dd, s.strain_mean,
                  s.series == 'A' ? "-" : fmt_pm(s.broken_mean, s.broken_sd, s.n, "%.2f").c_str(), n.c_str());
    md << buf;
  }
  if (seeds) md << "\nMean +- sample standard deviation over the samples (independently generated assemblies).\n";
  if (rising_tests) md << "\n" << kStillRisingNote << "\n";
  for (const auto& r : results) {
    const double p = paper_phi_deg(r.series, r.sigma3_mpa);
    char pcol[32] = "";
    if (std::isfinite(p)) std::snprintf(pcol, sizeof pcol, "%.1f", p);
    const char* reached = !r.peak_reached ? "" : *r.peak_reached ? "1" : "0";
    std::snprintf(buf, sizeof buf, "%s,%g,%d,%llu,%s,%s,%s,%s,%s,%.3f,%.3f,%s,%.4f,%g,%g,%s,%s,%s\n",
                  series_name(r.series), r.sigma3_mpa, r.seed_index, static_cast<unsigned long long>(r.seed),
                  cell(r.phi_peak_deg, "%.3f").c_str(), cell(r.axial_strain_at_peak, "%.5f").c_str(), reached,
                  cell(r.phi_residual_deg, "%.3f").c_str(), pcol, r.bonds_broken_pct, r.particles_broken_pct,
                  cell(r.volumetric_strain_final, "%.6f").c_str(), r.max_overlap_rel, r.stiffness_scale,
                  r.strength_scale, cell(r.lateral_error_mean, "%.5f").c_str(),
                  cell(r.lateral_error_at_peak, "%.5f").c_str(), r.state_hash.c_str());
    if (r.error.empty()) csv << buf;
    else md << "\n> test " << r.name << " failed: " << r.error << "\n";
  }
  // table3.csv last: its presence marks a finished campaign (breccia run).
  write_text_atomic(out_dir + "/table3.md", md.str());
  write_text_atomic(out_dir + "/table3.csv", csv.str());
}

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

struct Cell {
  int n = 0;
  double mean = 0.0, sd = 0.0, broken = 0.0, strain = 0.0, vol = 0.0;
  int still_rising = 0;  ///< rows with peak_reached 0
};

std::map<std::pair<std::string, double>, Cell> cells(const std::vector<Table3Row>& rows) {
  std::map<std::pair<std::string, double>, std::vector<const Table3Row*>> by;
  for (const auto& r : rows) by[{r.series, r.sigma3_mpa}].push_back(&r);
  std::map<std::pair<std::string, double>, Cell> out;
  for (const auto& [k, v] : by) {
    Cell c;
    c.n = static_cast<int>(v.size());
    for (const auto* r : v) {
      c.still_rising += r->peak_reached == 0 ? 1 : 0;
      c.mean += r->phi_peak_deg / c.n;
      c.broken += r->bonds_broken_pct / c.n;
      c.strain += r->axial_strain_at_peak / c.n;
      c.vol += r->volumetric_strain_final / c.n;
    }
    double ss = 0.0;
    for (const auto* r : v) ss += (r->phi_peak_deg - c.mean) * (r->phi_peak_deg - c.mean);
    c.sd = c.n > 1 ? std::sqrt(ss / (c.n - 1)) : 0.0;
    out[k] = c;
  }
  return out;
}

}  // namespace

std::vector<Table3Row> read_table3(const std::string& dir) {
  const std::string path = dir + "/table3.csv";
  std::string text;
  try {
    text = read_text_file(path, kMaxTableBytes, "Table 3");
  } catch (const FileError& e) {
    throw std::runtime_error(std::string(e.what()) + " (run the campaign into " + dir + " first)");
  }
  std::istringstream f(text);
  std::string line;
  std::getline(f, line);
  const auto head = split_csv(line);
  auto find = [&](const char* name) {
    for (std::size_t k = 0; k < head.size(); ++k)
      if (head[k] == name) return k;
    return head.size();
  };
  auto col = [&](const char* name) {
    const std::size_t k = find(name);
    if (k == head.size()) throw std::runtime_error(path + ": no column '" + std::string(name) + "'");
    return k;
  };
  const std::size_t cr = find("peak_reached");  // (not in the tables of earlier builds)
  const std::size_t cs = col("series"), c3 = col("sigma3_mpa"), cp = col("phi_peak_deg"),
                    ce = col("axial_strain_at_peak"), cb = col("bonds_broken_pct"),
                    cv = col("volumetric_strain_final"), ch = col("state_hash");
  std::vector<Table3Row> rows;
  for (int ln = 2; std::getline(f, line); ++ln) {
    if (line.empty()) continue;
    const auto v = split_csv(line);
    if (v.size() != head.size())
      throw std::runtime_error(path + ":" + std::to_string(ln) + ": " + std::to_string(v.size()) + " fields, header has " +
                               std::to_string(head.size()));
    Table3Row r;
    try {
      r.series = v[cs];
      r.sigma3_mpa = std::stod(v[c3]);
      r.phi_peak_deg = std::stod(v[cp]);
      r.axial_strain_at_peak = std::stod(v[ce]);
      r.bonds_broken_pct = std::stod(v[cb]);
      r.volumetric_strain_final = std::stod(v[cv]);
    } catch (const std::exception&) {
      throw std::runtime_error(path + ":" + std::to_string(ln) + ": a number does not parse");
    }
    if (cr < v.size() && (v[cr] == "0" || v[cr] == "1")) r.peak_reached = v[cr] == "1" ? 1 : 0;
    r.state_hash = v[ch];
    rows.push_back(r);
  }
  return rows;
}

void write_table3_comparison(const std::string& literal_dir, const std::vector<std::string>& calibrated_dirs,
                             const std::string& out_dir) {
  const auto lit = cells(read_table3(literal_dir));
  std::vector<Table3Row> pooled;
  std::string calibrated_dir;
  for (const auto& d : calibrated_dirs) {
    const auto rows = read_table3(d);
    pooled.insert(pooled.end(), rows.begin(), rows.end());
    calibrated_dir += (calibrated_dir.empty() ? "" : ", ") + d;
  }
  const auto cal = cells(pooled);
  auto role = [](const std::string& s, double s3) -> std::string {
    if (s == "A" && (s3 == 0.5 || s3 == 4.0)) return "fitted (s_k, on the fall 0.5 -> 4 MPa)";
    if (s == "B" && s3 == 1.0) return "target of the lambda fit (not reached: docs/validation.md)";
    if (s == "B-inf") return "control (no paper value)";
    return "predicted";
  };
  std::filesystem::create_directories(out_dir);
  std::ostringstream md, csv;
  md << "# Table 3: the paper read literally, calibrated, and the paper\n\n"
        "phi = peak friction angle (deg). Literal: " << literal_dir << "; calibrated: " << calibrated_dir
     << " (mean +- sample sd over its samples, n). docs/validation.md explains each column.\n\n"
        "| series | sigma_3 (MPa) | literal | calibrated | n | paper | calibrated - paper | bonds broken (%) | "
        "role |\n|---|---|---|---|---|---|---|---|---|\n";
  csv << "series,sigma3_mpa,phi_literal_deg,phi_calibrated_deg,phi_calibrated_sd_deg,samples,paper_phi_deg,"
         "bonds_broken_pct_calibrated,role,samples_still_rising\n";
  char buf[640];
  bool any_rising = false;
  for (const auto& [k, c] : cal) {
    const auto it = lit.find(k);
    const char code = series_code(k.first);
    const double p = code ? paper_phi_deg(code, k.second) : std::nan("");
    char l[32] = "-", pp[32] = "-", d[32] = "-";
    if (it != lit.end()) std::snprintf(l, sizeof l, "%.1f", it->second.mean);
    const bool lit_rising = it != lit.end() && it->second.still_rising > 0;
    any_rising = any_rising || lit_rising || c.still_rising > 0;
    if (std::isfinite(p)) {
      std::snprintf(pp, sizeof pp, "%.1f", p);
      std::snprintf(d, sizeof d, "%+.1f", c.mean - p);
    }
    char bb[32] = "-";
    if (k.first != "A") std::snprintf(bb, sizeof bb, "%.2f", c.broken);
    std::snprintf(buf, sizeof buf, "| %s | %g | %s%s | %s%.1f +- %.1f | %s | %s | %s | %s | %s |\n", k.first.c_str(),
                  k.second, lit_rising ? ">= " : "", l, c.still_rising ? ">= " : "", c.mean, c.sd,
                  (std::to_string(c.n) + (c.still_rising ? " (" + std::to_string(c.still_rising) + " still rising)"
                                                         : "")).c_str(),
                  pp, d, bb, role(k.first, k.second).c_str());
    md << buf;
    std::snprintf(buf, sizeof buf, "%s,%g,%s,%.3f,%.3f,%d,%s,%.3f,%s,%d\n", k.first.c_str(), k.second,
                  it != lit.end() ? l : "", c.mean, c.sd, c.n, std::isfinite(p) ? pp : "", c.broken,
                  role(k.first, k.second).c_str(), c.still_rising);
    csv << buf;
  }
  if (any_rising) md << "\n" << kStillRisingNote << "\n";
  // The paper's findings, checked on the calibrated means.
  auto phi = [&](const char* s, double s3) {
    const auto it = cal.find({s, s3});
    return it == cal.end() ? std::nan("") : it->second.mean;
  };
  auto broken = [&](const char* s, double s3) {
    const auto it = cal.find({s, s3});
    return it == cal.end() ? std::nan("") : it->second.broken;
  };
  md << "\n## The paper's findings on the calibrated campaign\n\n| finding | held? | numbers |\n|---|---|---|\n";
  auto row = [&](const std::string& what, bool ok, const std::string& nums) {
    md << "| " << what << " | " << (ok ? "**held**" : "not held") << " | " << nums << " |\n";
  };
  auto cell = [&](const char* s, double s3) {
    const auto it = cal.find({s, s3});
    return it == cal.end() ? Cell{} : it->second;
  };
  char n1[256];
  for (const char* s : {"A", "B"}) {
    bool falls = true;
    std::string nums;
    for (const double s3 : {0.5, 1.0, 2.0, 4.0}) {
      std::snprintf(n1, sizeof n1, "%.1f ", phi(s, s3));
      nums += n1;
    }
    falls = phi(s, 0.5) > phi(s, 4.0) && phi(s, 1.0) > phi(s, 4.0);
    row(std::string("phi falls as sigma_3 rises, series ") + s + " (0.5 > 4 and 1 > 4 MPa)", falls, nums + "deg");
  }
  {
    bool more = true;
    std::string nums;
    for (const double s3 : {0.5, 1.0, 2.0, 4.0}) {
      more = more && cell("A", s3).vol < cell("B", s3).vol;
      std::snprintf(n1, sizeof n1, "%g MPa: A %+.2f %%, B %+.2f %%; ", s3, 100.0 * cell("A", s3).vol,
                    100.0 * cell("B", s3).vol);
      nums += n1;
    }
    row("A dilates more than B (final volumetric strain, compression +)", more, nums);
  }
  {
    bool rising = true;
    std::string nums;
    for (const char* s : {"A", "B"}) {
      rising = rising && cell(s, 0.5).strain < cell(s, 4.0).strain;
      std::snprintf(n1, sizeof n1, "%s: %.1f -> %.1f %%; ", s, 100.0 * cell(s, 0.5).strain, 100.0 * cell(s, 4.0).strain);
      nums += n1;
    }
    row("axial strain at the peak grows with sigma_3 (0.5 -> 4 MPa)", rising, nums);
  }
  {
    // A's level: within 1.5 deg of the paper at 1 and 2 MPa once the mean
    // difference over the four pressures (a common offset, at most 2 deg)
    // is taken off.
    double offset = 0.0;
    for (const double s3 : {0.5, 1.0, 2.0, 4.0}) offset += 0.25 * (phi("A", s3) - paper_phi_deg('A', s3));
    const double d1 = phi("A", 1.0) - paper_phi_deg('A', 1.0) - offset;
    const double d2 = phi("A", 2.0) - paper_phi_deg('A', 2.0) - offset;
    std::snprintf(n1, sizeof n1, "common offset %+.1f deg; then 1 MPa %+.1f, 2 MPa %+.1f deg", offset, d1, d2);
    row("A at 1 and 2 MPa within 1.5 deg of the paper after a common offset of at most 2 deg",
        std::fabs(offset) <= 2.0 && std::fabs(d1) <= 1.5 && std::fabs(d2) <= 1.5, n1);
    bool rising = cell("A", 0.5).strain <= 0.05;
    double prev_strain = -1.0;
    std::string strains;
    for (const double s3 : {0.5, 1.0, 2.0, 4.0}) {
      rising = rising && cell("A", s3).strain > prev_strain;
      prev_strain = cell("A", s3).strain;
      std::snprintf(n1, sizeof n1, "%.1f ", 100.0 * cell("A", s3).strain);
      strains += n1;
    }
    row("A peaks by 5 % axial strain at 0.5 MPa, later at each higher sigma_3", rising, strains + "%");
    std::snprintf(n1, sizeof n1, "0.5 MPa: %+.2f %%, 1 MPa: %+.2f %%", 100.0 * cell("A", 0.5).vol,
                  100.0 * cell("A", 1.0).vol);
    row("A dilates at 0.5 and 1 MPa (final volumetric strain < 0)", cell("A", 0.5).vol < 0.0 && cell("A", 1.0).vol < 0.0,
        n1);
  }
  const double fall = phi("A", 0.5) - phi("A", 4.0);
  std::snprintf(n1, sizeof n1, "%.1f deg (paper 4.2)", fall);
  row("A: phi falls by 4.2 +- 0.5 deg from 0.5 to 4 MPa (fitted)", std::fabs(fall - 4.2) <= 0.5, n1);
  bool lower = true;
  std::string nums;
  for (const double s3 : {1.0, 2.0, 4.0}) {
    const double d = phi("A", s3) - phi("B", s3);
    lower = lower && d >= 6.0;
    std::snprintf(n1, sizeof n1, "%g MPa: %.1f; ", s3, d);
    nums += n1;
  }
  row("B at least 6 deg below A at 1, 2, 4 MPa (paper: 8.8, 8.1, 7.3)", lower, nums);
  const double drop = phi("B", 0.5) - phi("B", 1.0);
  std::snprintf(n1, sizeof n1, "%.1f deg (paper 7.6)", drop);
  row("B at 0.5 MPa at least 4 deg above B at 1 MPa", drop >= 4.0, n1);
  bool more = true, every = true;
  nums.clear();
  double prev = -1.0;
  for (const double s3 : {0.5, 1.0, 2.0, 4.0}) {
    const double b = broken("B", s3);
    every = every && b > 0.0;
    more = more && b > prev;
    prev = b;
    std::snprintf(n1, sizeof n1, "%g MPa: %.2f %%; ", s3, b);
    nums += n1;
  }
  row("bonds break at every sigma_3, and more at higher sigma_3", every && more, nums);
  nums.clear();
  bool below_inf = true;
  for (const double s3 : {0.5, 1.0, 2.0, 4.0}) {
    const double d = phi("B-inf", s3) - phi("B", s3);
    below_inf = below_inf && d > 0.0;
    std::snprintf(n1, sizeof n1, "%g MPa: %+.1f; ", s3, d);
    nums += n1;
  }
  row("breakage itself lowers phi (B-inf - B > 0)", below_inf, nums);
  write_text_atomic(out_dir + "/table3_comparison.md", md.str());
  write_text_atomic(out_dir + "/table3_comparison.csv", csv.str());
}

}  // namespace breccia
