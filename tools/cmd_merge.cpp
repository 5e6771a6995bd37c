// breccia merge DIR: Table 3 and the manifest of hashes from the complete
// tests of a plan folder; names the missing ones (lib/app/merge.hpp).
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "app/merge.hpp"

namespace breccia::cli {

void add_merge(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("merge", "table3.csv/md and manifest.json from the complete tests of a plan "
                                          "folder; exit 3 when some are missing (docs/cluster.md)");
  auto dir = std::make_shared<std::string>();
  cmd->add_option("dir", *dir, "plan folder (breccia plan --out, or a campaign's output folder)")->required();
  cmd->callback([dir, &exit_code] {
    MergeReport rep;
    try {
      rep = merge_campaign(*dir);
    } catch (const MergeError& e) {
      std::fprintf(stderr, "breccia: error: %s\n", e.what());
      exit_code = 2;
      return;
    }
    // A crush campaign's tables are crush.csv and crush.md (app/crush_merge.hpp).
    // An oedometer campaign's, oedometer.csv and oedometer.md (app/oedometer_merge.hpp).
    const bool any = !rep.plan.tests.empty();
    const std::string stem = any && rep.plan.tests.front().is_crush       ? "crush"
                             : any && rep.plan.tests.front().is_oedometer ? "oedometer"
                                                                          : "table3";
    std::printf("merge: %zu of %zu tests complete; %s/%s.csv, %s/%s.md, %s/manifest.json\n", rep.results.size(),
                rep.plan.tests.size(), dir->c_str(), stem.c_str(), dir->c_str(), stem.c_str(), dir->c_str());
    for (const auto& [name, why] : rep.missing) std::fprintf(stderr, "breccia: missing %s: %s\n", name.c_str(), why.c_str());
    // Missing tests are an outcome a workflow can act on (run them again), not an error.
    exit_code = rep.missing.empty() ? 0 : 3;
  });
}

}  // namespace breccia::cli
