// The end of `breccia run` for an oedometer campaign: one line per test, the
// tables the merge wrote, and the figures (tools/plot/oedometer_figures.py).
#include <cmath>
#include <cstdio>

#include "commands.hpp"
#include "app/campaign.hpp"

namespace breccia::cli {

int run_plot_script(const std::vector<std::string>& args, const char* who);  // cmd_plot.cpp
std::string plot_self_exe();                                                  // cmd_plot.cpp

void print_oedometer_result(const TestResult& r) {
  char yield[48] = "no yield found";
  if (r.yield_stress > 0.0) std::snprintf(yield, sizeof yield, "yield %.4g MPa", r.yield_stress / 1e6);
  std::printf("%s: %d stages (%d capped), e %.4f -> %.4f at the largest stress, %s, C_c=%.4g, C_s=%.4g, B_r=%.4f, "
              "breaks %d, %lld steps, %.1f s, state_hash=%s\n",
              r.name.c_str(), r.stages, r.stages_capped, r.e_initial, r.e_at_max, yield, r.compression_index,
              r.swelling_index, r.hardin_br, r.breaks, static_cast<long long>(r.steps), r.wall_seconds,
              r.state_hash.c_str());
}

int finish_oedometer_run(const std::vector<TestResult>& res, const std::string& out) {
  int failed = 0;
  for (const auto& r : res) {
    if (!r.error.empty()) {
      std::fprintf(stderr, "breccia: test %s failed: %s\n", r.name.c_str(), r.error.c_str());
      ++failed;
      continue;
    }
    if (!r.warning.empty()) std::fprintf(stderr, "breccia: warning: %s\n", r.warning.c_str());
    if (r.stages_capped > 0)
      std::fprintf(stderr, "breccia: warning: test %s: %d stages stopped at their step cap before balancing "
                   "(raise oedometer.max_stage_steps or compaction.max_steps)\n", r.name.c_str(), r.stages_capped);
    print_oedometer_result(r);
  }
  std::printf("results: %s/oedometer.md, %s/oedometer.csv, %s/oedometer_stages.csv\n", out.c_str(), out.c_str(),
              out.c_str());
  if (failed) return 1;
  // Without Python's plotting packages the tables stand alone (`breccia plot OUT` later).
  const int rc = run_plot_script({"oedometer", out}, "run");
  if (rc != 0)
    std::fprintf(stderr, "breccia: warning: the figures were not drawn (exit %d); the tables are written: draw "
                 "them later with `breccia plot %s`\n", rc, out.c_str());
  return 0;
}

}  // namespace breccia::cli
