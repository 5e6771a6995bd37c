// SIGINT and SIGTERM during a run: the first asks every running test to stop at
// its next step and write a checkpoint; a second one ends the process at once.
#include <csignal>
#include <unistd.h>

#include "commands.hpp"
#include "app/interrupt.hpp"

namespace breccia::cli {
namespace {
extern "C" void on_stop_signal(int sig) {
  request_stop(sig);
  static const char msg[] =
      "\nbreccia: stopping: each running test writes a checkpoint (send the signal again to quit at once)\n";
  [[maybe_unused]] const auto n = write(STDERR_FILENO, msg, sizeof msg - 1);
}
}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sa.sa_flags = SA_RESETHAND;  // the second signal: the default action
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int stop_exit_code() {
  const int sig = stop_signal();
  return sig > 0 ? 128 + sig : 0;
}

}  // namespace breccia::cli
