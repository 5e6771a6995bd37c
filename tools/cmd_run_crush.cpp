// The end of `breccia run` for a crush campaign: one line per grain, the
// tables the merge wrote, and the figures (tools/plot/crush_figures.py).
#include <cstdio>

#include "commands.hpp"
#include "app/campaign.hpp"

namespace breccia::cli {

int run_plot_script(const std::vector<std::string>& args, const char* who);  // cmd_plot.cpp
std::string plot_self_exe();                                                  // cmd_plot.cpp

void print_crush_result(const TestResult& r) {
  std::printf("%s: d=%g m, F_peak=%.6g N/m, sigma=%.6g MPa, %d fragments, breaks %d (tension %d, compression %d, "
              "shear %d), %lld steps, %.1f s, state_hash=%s\n",
              r.name.c_str(), r.diameter, r.peak_force, r.crush_sigma / 1e6, r.fragments, r.breaks,
              r.breaks_tension, r.breaks_compression, r.breaks_shear, static_cast<long long>(r.steps),
              r.wall_seconds, r.state_hash.c_str());
}

int finish_crush_run(const std::vector<TestResult>& res, const std::string& out) {
  int failed = 0;
  for (const auto& r : res) {
    if (!r.error.empty()) {
      std::fprintf(stderr, "breccia: test %s failed: %s\n", r.name.c_str(), r.error.c_str());
      ++failed;
      continue;
    }
    if (!r.warning.empty()) std::fprintf(stderr, "breccia: warning: %s\n", r.warning.c_str());
    print_crush_result(r);
  }
  std::printf("results: %s/crush.md, %s/crush.csv, %s/crush_sizes.csv, %s/crush_fit.json\n", out.c_str(),
              out.c_str(), out.c_str(), out.c_str());
  if (failed) return 1;
  // The figures belong to the run; without Python's plotting packages the
  // tables stand alone, and `breccia plot OUT` draws them later.
  const int rc = run_plot_script({"crush", out, "--breccia", plot_self_exe()}, "run");
  if (rc != 0)
    std::fprintf(stderr, "breccia: warning: the figures were not drawn (exit %d); the tables are written: draw "
                 "them later with `breccia plot %s`\n", rc, out.c_str());
  return 0;
}

}  // namespace breccia::cli
