// breccia: run, resume, inspect, replay, diff, export and plot simulations.
#include <cstdio>
#include <exception>
#include <functional>
#include <string>

#include "commands.hpp"

int main(int argc, char** argv) {
  namespace c = breccia::cli;
  CLI::App app{"breccia: 2D DEM of breakable convex polygon particles"};
  app.name("breccia");  // not argv[0]: the help (and the man page made from it) reads the same anywhere
  app.require_subcommand(1);
  app.set_version_flag("--version", std::function<std::string()>(c::build_description),
                       "the version and the build (compiler, SIMD, OpenMP, C API ABI)");
  app.footer("`breccia help COMMAND` (or `breccia COMMAND --help`) describes a command.");
  int code = 0;
  // Every command, registered by name: a command file missing from the build
  // is a link error, not a command silently gone.
  for (auto* add : {&c::add_run, &c::add_resume, &c::add_inspect, &c::add_replay, &c::add_diff, &c::add_export,
                    &c::add_plot, &c::add_snapshot, &c::add_calibrate, &c::add_table3, &c::add_plan, &c::add_merge})
    add(app, code);
  // `breccia help [COMMAND]`, and a mistyped command: what git and cargo do.
  const std::string first = argc > 1 ? argv[1] : "";
  auto unknown = [&](const std::string& word) {
    const std::string near = c::closest_command(app, word);
    std::fprintf(stderr, "breccia: '%s' is not a command.%s (`breccia --help` lists them)\n", word.c_str(),
                 near.empty() ? "" : (" Did you mean '" + near + "'?").c_str());
    return 2;
  };
  if (first == "help") {
    if (argc == 2) {
      std::fputs(app.help().c_str(), stdout);
      return 0;
    }
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      if (sub->get_name() == argv[2]) {
        std::fputs(sub->help("breccia").c_str(), stdout);
        return 0;
      }
    return unknown(argv[2]);
  }
  if (!first.empty() && first[0] != '-' && c::closest_command(app, first) != first) return unknown(first);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 2 (as getopt tools do).
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "breccia: error: %s\n", e.what());
    return 2;
  }
  return code;
}
