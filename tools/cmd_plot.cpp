// breccia plot DIR: the figures of a campaign (docs/figures.md), drawn by
// tools/plot/breccia_plot.py with Debian's /usr/bin/python3 and matplotlib.
// Also the helpers that find and run that script, shared with cmd_snapshot.cpp.
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"

namespace breccia::cli {

namespace fs = std::filesystem;

/// This program's path (for the script, which calls back `breccia snapshot`).
std::string plot_self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("breccia") : p.string();
}

/// tools/plot/breccia_plot.py: $BRECCIA_PLOT_SCRIPT, else beside the build tree
/// (<exe>/../../tools/plot), an install (<exe>/../share/breccia/plot), or the
/// source tree this file was compiled from. Empty, with `tried` filled, if none.
std::string find_plot_script(std::string& tried) {
  const char* env = std::getenv("BRECCIA_PLOT_SCRIPT");
  if (env && *env) {
    tried = std::string("BRECCIA_PLOT_SCRIPT=") + env;
    return fs::is_regular_file(env) ? std::string(env) : std::string();
  }
  const fs::path exe_dir = fs::path(plot_self_exe()).parent_path();
  const fs::path candidates[] = {
      exe_dir / ".." / ".." / "tools" / "plot" / "breccia_plot.py",
      exe_dir / ".." / "share" / "breccia" / "plot" / "breccia_plot.py",
      fs::path(__FILE__).parent_path() / "plot" / "breccia_plot.py",
  };
  tried.clear();
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return fs::weakly_canonical(c, ec).string();
    tried += (tried.empty() ? "" : ", ") + c.lexically_normal().string();
  }
  return {};
}

/// Runs `python3 breccia_plot.py args...` (python: $BRECCIA_PYTHON, else
/// /usr/bin/python3) and returns its exit status; 2 with a message on stderr
/// when the script or the interpreter is missing. `who` names the command in
/// messages.
int run_plot_script(const std::vector<std::string>& args, const char* who) {
  std::string tried;
  const std::string script = find_plot_script(tried);
  if (script.empty()) {
    std::fprintf(stderr,
                 "breccia %s: cannot find the plotting script tools/plot/breccia_plot.py (looked at %s); "
                 "set BRECCIA_PLOT_SCRIPT to its path\n",
                 who, tried.c_str());
    return 2;
  }
  const char* env = std::getenv("BRECCIA_PYTHON");
  const std::string python = env && *env ? env : "/usr/bin/python3";
  if (access(python.c_str(), X_OK) != 0) {
    std::fprintf(stderr, "breccia %s: %s not found: install the Debian package python3 (apt-get install python3 "
                 "python3-numpy python3-matplotlib)\n", who, python.c_str());
    return 2;
  }
  std::vector<std::string> argv_s{python, script};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) {
    std::fprintf(stderr, "breccia %s: fork failed: %s\n", who, std::strerror(errno));
    return 2;
  }
  if (pid == 0) {
    setenv("BRECCIA_EXE", plot_self_exe().c_str(), 1);
    execv(python.c_str(), argv.data());
    std::fprintf(stderr, "breccia %s: cannot run %s: %s\n", who, python.c_str(), std::strerror(errno));
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 2;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  std::fprintf(stderr, "breccia %s: the plotting script was killed (signal %d)\n", who,
               WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return 2;
}

void add_plot(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("plot", "draw the figures of a campaign's output folder (PNG)");
  struct Opts {
    std::string dir, out;
    bool no_snapshots = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("dir", o->dir, "a campaign's output folder (what `breccia run --out DIR` wrote)")->required();
  cmd->add_option("-o,--out", o->out, "folder for the figures (default: DIR/figures)");
  cmd->add_flag("--no-snapshots", o->no_snapshots, "skip the particle pictures of each test's final state");
  cmd->footer("Needs /usr/bin/python3 with Debian's python3-numpy and python3-matplotlib.\n"
              "Environment: BRECCIA_PLOT_SCRIPT (the script), BRECCIA_PYTHON (the interpreter).");
  cmd->callback([o, &exit_code] {
    std::vector<std::string> args{"campaign", o->dir, "--breccia", plot_self_exe()};
    if (!o->out.empty()) args.insert(args.end(), {"--out", o->out});
    if (o->no_snapshots) args.push_back("--no-snapshots");
    exit_code = run_plot_script(args, "plot");
  });
}

}  // namespace breccia::cli
