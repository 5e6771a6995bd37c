// breccia table3 --literal DIR --calibrated DIR: Table 3 in three columns
// (the paper read literally, calibrated, the paper) and the paper's findings
// checked on the calibrated campaign (lib/app/table3.hpp).
#include <cstdio>

#include "commands.hpp"
#include "app/table3.hpp"

namespace breccia::cli {

void add_table3(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("table3", "Table 3 beside the paper: literal, calibrated, paper");
  struct Opts {
    std::string literal = "results/paper-literal", out;
    std::vector<std::string> calibrated{"results/paper"};
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--literal", o->literal, "output folder of `breccia run --literal`")->capture_default_str();
  cmd->add_option("--calibrated", o->calibrated,
                  "output folder(s) of `breccia run`; several (other samples, --first-seed) are pooled")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "where to write table3_comparison.md/.csv (default: the calibrated folder)");
  cmd->callback([o, &exit_code] {
    const std::string out = o->out.empty() ? o->calibrated.front() : o->out;
    write_table3_comparison(o->literal, o->calibrated, out);
    std::printf("table3: %s/table3_comparison.md, %s/table3_comparison.csv\n", out.c_str(), out.c_str());
    exit_code = 0;
  });
}

}  // namespace breccia::cli
