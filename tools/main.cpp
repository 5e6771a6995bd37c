// breccia: run, resume, inspect, replay, diff, export and plot simulations.
#include <cstdio>
#include <exception>

#include "commands.hpp"

// Subcommands not yet built are weak so the CLI links while they are written.
namespace breccia::cli {
#define BRECCIA_WEAK_CMD(name) \
  __attribute__((weak)) void name(CLI::App&, int&);
BRECCIA_WEAK_CMD(add_resume)
BRECCIA_WEAK_CMD(add_inspect)
BRECCIA_WEAK_CMD(add_replay)
BRECCIA_WEAK_CMD(add_diff)
BRECCIA_WEAK_CMD(add_export)
BRECCIA_WEAK_CMD(add_plot)
BRECCIA_WEAK_CMD(add_snapshot)
BRECCIA_WEAK_CMD(add_calibrate)
BRECCIA_WEAK_CMD(add_table3)
BRECCIA_WEAK_CMD(add_plan)
BRECCIA_WEAK_CMD(add_merge)
#undef BRECCIA_WEAK_CMD
}  // namespace breccia::cli

int main(int argc, char** argv) {
  namespace c = breccia::cli;
  CLI::App app{"breccia: 2D DEM of breakable convex polygon particles"};
  app.require_subcommand(1);
  app.set_version_flag("--version", BRECCIA_VERSION_STRING);
  int code = 0;
  c::add_run(app, code);
  for (auto* f : {&c::add_resume, &c::add_inspect, &c::add_replay, &c::add_diff, &c::add_export, &c::add_plot,
                  &c::add_snapshot, &c::add_calibrate, &c::add_table3, &c::add_plan, &c::add_merge})
    if (*f) (*f)(app, code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "breccia: error: %s\n", e.what());
    return 2;
  }
  return code;
}
