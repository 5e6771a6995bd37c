// breccia replay RECORD [--from-checkpoint K]: re-executes a run record and
// verifies every recorded hash. Exit status 0 only when bit-identical, 1 on a
// divergence, 2 when the replay could not be carried out (a corrupt or forged
// record), 3 when everything in the record reproduced but the record was not
// closed (cut off, or its writer died), or an old record (version 1, 2) was
// closed after steps that no hash covers.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "format/call_registry.hpp"
#include "format/replay.hpp"

namespace breccia::cli {

// Calls are applied through the one registry of journalled calls
// (format/call_registry.hpp): the core's, the protocol's and, since the CLI links
// the C API's objects, the C API's, so records written through either replay.
void add_replay(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("replay", "re-execute a run record and verify every recorded hash");
  struct Opts {
    std::string record;
    int from = 0;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("record", o->record, "run record (.brr)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--from-checkpoint", o->from, "start from embedded checkpoint K (0 = the initial state)")
      ->check(non_negative_integer())
      ->capture_default_str();
  cmd->callback([o, &exit_code] {
    const RecordReader rec(o->record);
    const ReplayResult r = replay_record(rec, o->from, apply_call);
    if (!r.record_warning.empty()) std::fprintf(stderr, "breccia: warning: %s\n", r.record_warning.c_str());
    std::printf("%s\n", r.summary().c_str());
    if (r.identical) {
      std::printf("steps %lld to %lld, %lld checkpoints and %lld calls\n", static_cast<long long>(r.start_step),
                  static_cast<long long>(r.end_step), static_cast<long long>(r.checkpoints_checked),
                  static_cast<long long>(r.calls_applied));
    } else if (r.diverged && !r.error.empty()) {
      std::fprintf(stderr, "breccia: replay also stopped: %s\n", r.error.c_str());
    }
    exit_code = r.identical ? 0 : r.diverged ? 1 : (r.incomplete || r.unverified_end) ? 3 : 2;
  });
}

}  // namespace breccia::cli
