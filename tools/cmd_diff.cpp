// breccia diff A B: array-by-array comparison of two states (checkpoints, or
// the last checkpoint of a record). Exit status 0 when bit-identical, 1 not.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "format/diff.hpp"
#include "format/protocol_blob.hpp"
#include "format/record.hpp"
#include "format/state_hash.hpp"

namespace breccia::cli {

void add_diff(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("diff", "compare two states array by array");
  struct Opts {
    std::string a, b;
    bool all = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("a", o->a, "checkpoint or run record")->required()->check(CLI::ExistingFile);
  cmd->add_option("b", o->b, "checkpoint or run record")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--all", o->all, "list identical arrays too");
  cmd->callback([o, &exit_code] {
    const LoadedCheckpoint a = load_any_state(o->a), b = load_any_state(o->b);
    std::printf("A: %s: step %lld, state hash %s\n", o->a.c_str(), static_cast<long long>(a.world.step),
                hash_hex(a.info.state_hash).c_str());
    std::printf("B: %s: step %lld, state hash %s\n", o->b.c_str(), static_cast<long long>(b.world.step),
                hash_hex(b.info.state_hash).c_str());
    const WorldDiff d = diff_worlds(a.world, b.world);
    // The protocol state (a test's spec and stage) changes a run's future as
    // the World does: two states are identical only if both agree.
    const std::string proto = protocol_difference(a.protocol_blob, b.protocol_blob);
    if (d.identical() && !proto.empty()) {
      std::printf("arrays identical\n");
    } else {
      std::fputs(format_diff(d, o->all).c_str(), stdout);
    }
    if (const ArrayDiff* f = d.first_difference())
      std::printf("first difference: %s[%lld]\n", f->name.c_str(), static_cast<long long>(f->first_index));
    if (!proto.empty())
      std::printf("protocol differs (protocol hash %s vs %s): %s\n", hash_hex(protocol_hash(a.protocol_blob)).c_str(),
                  hash_hex(protocol_hash(b.protocol_blob)).c_str(), proto.c_str());
    exit_code = d.identical() && proto.empty() ? 0 : 1;
  });
}

}  // namespace breccia::cli
