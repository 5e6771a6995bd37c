// breccia resume CKPT [--steps N | --until-stage S] [--out DIR]: continue a run
// from a checkpoint. Loads it (the file is fully validated first); a biaxial
// test's checkpoint resumes its protocol (stage, controllers) exactly, any other
// runs plain steps. Writes DIR/final.brc and prints state_hash=<16 hex>.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "io/checkpoint.hpp"
#include "io/protocol_blob.hpp"
#include "io/state_hash.hpp"

namespace breccia::cli {
namespace {

struct ResumeOptions {
  std::string checkpoint;
  std::string out = ".";
  std::int64_t steps = 0;
  std::int64_t checkpoint_every = 0;  ///< 0: only final.brc
  int threads = 0;                    ///< 0: as saved (not physics: the bits do not depend on it)
  std::string until_stage;            ///< biaxial tests: run until this stage begins
  bool steps_given = false;
};

Stage parse_stage(const std::string& s) {
  if (s == "compaction") return Stage::compaction;
  if (s == "shear") return Stage::shear;
  return Stage::done;
}

/// A biaxial test: its own step (boundary control, stage changes) until the
/// stage or step count is reached; the blob is re-encoded as it goes.
void advance_test(World& w, std::string& protocol_blob, const ResumeOptions& o) {
  const ProtocolImage p = decode_protocol(protocol_blob);
  BiaxialTest t(p.spec, std::move(w), p.state);
  const Stage until = o.until_stage.empty() ? Stage::done : parse_stage(o.until_stage);
  const std::int64_t end = o.steps_given ? t.world().step + o.steps : INT64_MAX;
  auto blob = [&] { return encode_protocol({t.spec(), t.state(), p.shear}); };
  while (t.world().step < end && static_cast<int>(t.state().stage) < static_cast<int>(until) &&
         t.state().stage != Stage::done && !(t.state().stage == Stage::shear && !p.shear)) {
    t.step();
    if (o.checkpoint_every > 0 && t.world().step % o.checkpoint_every == 0)
      save_checkpoint(o.out + "/checkpoint.brc", t.world(), blob());
  }
  std::printf("stage: %s, axial strain %.5f\n", stage_name(t.state().stage), t.axial_strain());
  protocol_blob = blob();
  w = std::move(t.world());
}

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
  if (c.protocol_blob.rfind("BIAX", 0) == 0) {
    advance_test(c.world, c.protocol_blob, o);
  } else {
    if (!o.until_stage.empty()) throw std::invalid_argument("--until-stage needs a biaxial test checkpoint");
    advance(c.world, c.protocol_blob, o);
  }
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
  auto* steps = cmd->add_option("--steps", o->steps, "steps to run (biaxial test default: to its end)")
                    ->check(CLI::NonNegativeNumber);
  cmd->add_option("--until-stage", o->until_stage, "biaxial test: run until this stage begins")
      ->check(CLI::IsMember({"shear", "done"}))
      ->excludes(steps);
  cmd->add_option("--out", o->out, "output folder for final.brc")->capture_default_str();
  cmd->add_option("--checkpoint-every", o->checkpoint_every, "also write OUT/checkpoint.brc every N steps")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", o->threads, "OpenMP threads (default: as saved)")->check(CLI::Range(1, 256));
  cmd->callback([o, steps, &exit_code] {
    o->steps_given = steps->count() > 0;
    exit_code = run_resume(*o);
  });
}

}  // namespace breccia::cli
