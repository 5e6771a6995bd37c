// breccia resume CKPT [--steps N] [--out DIR]: continue a run from a checkpoint.
// Loads it (the file is fully validated first), runs N steps, writes
// DIR/final.brc with the same protocol blob and prints state_hash=<16 hex>.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "io/checkpoint.hpp"
#include "io/state_hash.hpp"

namespace breccia::cli {
namespace {

struct ResumeOptions {
  std::string checkpoint;
  std::string out = ".";
  std::int64_t steps = 0;
  std::int64_t checkpoint_every = 0;  ///< 0: only final.brc
  int threads = 0;                    ///< 0: as saved (not physics: the bits do not depend on it)
};

/// Advances the resumed state. Only plain steps for now; a protocol-aware
/// driver (--until-stage, from the blob) slots in here and updates the blob.
void advance(World& w, std::string& protocol_blob, const ResumeOptions& o) {
  const std::int64_t end = w.step + o.steps;
  while (w.step < end) {
    std::int64_t n = end - w.step;
    if (o.checkpoint_every > 0) n = std::min(n, o.checkpoint_every - w.step % o.checkpoint_every);
    step_world(w, n);
    if (o.checkpoint_every > 0 && w.step % o.checkpoint_every == 0 && w.step < end)
      save_checkpoint(o.out + "/checkpoint.brc", w, protocol_blob);
  }
}

int run_resume(const ResumeOptions& o) {
  LoadedCheckpoint c = load_checkpoint(o.checkpoint);
  if (o.threads > 0) c.world.config.threads = o.threads;
  std::filesystem::create_directories(o.out);
  advance(c.world, c.protocol_blob, o);
  save_checkpoint(o.out + "/final.brc", c.world, c.protocol_blob);
  std::printf("resumed %s at step %lld, now step %lld: %s/final.brc\n", o.checkpoint.c_str(),
              static_cast<long long>(c.info.step), static_cast<long long>(c.world.step), o.out.c_str());
  std::printf("state_hash=%s\n", hash_hex(state_hash(c.world)).c_str());
  return 0;
}

}  // namespace

void add_resume(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("resume", "continue a run from a checkpoint");
  auto o = std::make_shared<ResumeOptions>();
  cmd->add_option("checkpoint", o->checkpoint, "checkpoint (.brc)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--steps", o->steps, "steps to run")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--out", o->out, "output folder for final.brc")->capture_default_str();
  cmd->add_option("--checkpoint-every", o->checkpoint_every, "also write OUT/checkpoint.brc every N steps")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", o->threads, "OpenMP threads (default: as saved)")->check(CLI::Range(1, 256));
  cmd->callback([o, &exit_code] { exit_code = run_resume(*o); });
}

}  // namespace breccia::cli
