// breccia resume CKPT [--steps N | --until-stage S] [--out DIR]: continue a run
// from a checkpoint. Loads it (the file is fully validated first). A campaign
// test's checkpoint (checkpoint.json beside it) continues the test in its own
// folder: its curves.csv, breaks.csv, and at its end summary.json, final.brc.
// Any other checkpoint in a test's folder (peak.brc, a checkpoint.brc whose
// tracker is gone) is refused: it cannot continue the test, and must not
// write beside the test's files. Any other biaxial test's checkpoint resumes
// its protocol (stage, controllers) exactly, any other state runs plain
// steps; those write OUT/final.brc, beside the checkpoint unless --out says
// otherwise, and never over an existing file without --force. A finished
// test is refused, saying why. Prints state_hash=<16 hex>.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "app/campaign.hpp"
#include "app/crush_run.hpp"
#include "app/oedometer_run.hpp"
#include "format/crush_blob.hpp"
#include "format/oedometer_blob.hpp"
#include "format/checkpoint.hpp"
#include "app/interrupt.hpp"
#include "app/json_file.hpp"
#include "app/test_lock.hpp"
#include "format/protocol_blob.hpp"
#include "format/state_hash.hpp"
#include "app/test_tracker.hpp"

namespace breccia::cli {
namespace {

struct ResumeOptions {
  std::string checkpoint;
  std::string out;  ///< "": the checkpoint's folder
  std::int64_t steps = 0;
  std::int64_t checkpoint_every = 0;  ///< 0: only final.brc
  int threads = 0;                    ///< 0: as saved (not physics: the bits do not depend on it)
  std::string until_stage;            ///< biaxial tests: run until this stage begins
  std::int64_t dump_every = 0;  ///< campaign tests: VTK dumps as `run --dump-every`
  bool steps_given = false;
  bool out_given = false;
  bool force = false;  ///< write over an existing OUT/final.brc, OUT/checkpoint.brc
};

namespace fs = std::filesystem;

/// The folder a file lies in ("." for a bare file name).
std::string folder_of(const std::string& path) {
  const fs::path p = fs::path(path).parent_path();
  return p.empty() ? "." : p.string();
}

/// A campaign test's folder: run --test writes spec.json first, a test its
/// curves.csv from its first step, summary.json at its end.
bool is_test_folder(const std::string& dir) {
  std::error_code ec;
  for (const char* f : {"spec.json", "curves.csv", "summary.json"})
    if (fs::exists(dir + "/" + f, ec)) return true;
  return false;
}

/// A campaign test from its checkpoint and tracker, in its folder, to its end
/// or --steps more; stopped again (a signal, --steps), it says how to go on.
int resume_campaign_test(const ResumeOptions& o, const LoadedCheckpoint& c, const ProtocolImage& p) {
  if (o.out_given)
    throw std::invalid_argument("--out: " + o.checkpoint + " is a campaign test's checkpoint; the test goes on in "
                                "its own folder (its curves.csv, breaks.csv and summary.json are there)");
  if (!o.until_stage.empty())
    throw std::invalid_argument("--until-stage: not for a campaign test's checkpoint (use --steps N)");
  const std::string dir = folder_of(o.checkpoint);
  // One process at a time in the folder (a second resume, or a run --test).
  const TestFolderLock lock(dir);
  TestControl ctl;
  ctl.resume_from = o.checkpoint;
  if (o.steps_given) ctl.stop_at_step = c.world.step + o.steps;
  ctl.dump_every = o.dump_every;
  install_stop_handlers();
  const TestResult r = run_test(p.spec, p.shear, dir,
                                o.threads > 0 ? o.threads : c.world.config.threads, o.checkpoint_every, {}, {},
                                kRecordCheckpointEvery, ctl);
  if (!r.paused_at.empty()) {
    std::printf("%s: stopped at step %lld (resumed at step %lld); to go on:\n  breccia resume %s\n", r.name.c_str(),
                static_cast<long long>(r.steps), static_cast<long long>(c.world.step), r.paused_at.c_str());
    std::printf("state_hash=%s\n", r.state_hash.c_str());
    return stop_exit_code();
  }
  if (!r.warning.empty()) std::fprintf(stderr, "breccia: warning: %s\n", r.warning.c_str());
  std::printf("%s: finished (resumed at step %lld): %s, %lld steps, summary %s/summary.json\n", r.name.c_str(),
              static_cast<long long>(c.world.step), peak_text(r).c_str(), static_cast<long long>(r.steps),
              r.dir.c_str());
  std::printf("state_hash=%s\n", r.state_hash.c_str());
  // The last test of a stopped campaign to finish completes its Table 3.
  const std::string campaign = fs::path(r.dir).parent_path().string();
  if (!campaign.empty() && !fs::exists(campaign + "/table3.csv") && complete_table3(campaign))
    std::printf("every test of %s is finished: %s/table3.md, %s/table3.csv\n", campaign.c_str(), campaign.c_str(),
                campaign.c_str());
  return 0;
}

/// A biaxial test that has reached its end cannot be continued: say why.
void refuse_finished(const ResumeOptions& o, const LoadedCheckpoint& c, const ProtocolImage& p) {
  const bool done = p.state.stage == Stage::done || (p.state.stage == Stage::shear && !p.shear);
  const fs::path summary = fs::path(o.checkpoint).parent_path() / "summary.json";
  std::error_code ec;
  if (!done && !fs::exists(summary, ec)) return;
  // Which step is whose: the checkpoint's own, and the end the summary records.
  std::string when = "stage done at step " + std::to_string(c.world.step);
  if (done && !p.shear) when = "compacted, no shearing, at step " + std::to_string(c.world.step);
  if (!done) {
    when = "summary.json written";
    try {
      const OrderedJson j = read_json_file(summary.string(), "summary");
      when += " at step " + std::to_string(JsonFields(j, summary.string()).integer("steps", 0, INT64_MAX));
    } catch (const std::exception&) {
      // (an unreadable summary: its step is not quoted)
    }
    when += "; this checkpoint is of step " + std::to_string(c.world.step);
  }
  char strain[32];
  std::snprintf(strain, sizeof strain, "%g", p.spec.shear.final_strain);
  throw std::invalid_argument(o.checkpoint + ": the test " + p.spec.name + " is finished (" + when +
                              "): there is nothing to resume, and " + (o.steps_given ? "--steps" : "resuming") +
                              " cannot extend it (its curves, peak and summary are those of a test that ends at "
                              "shear.final_strain = " + strain + "). To shear further, run its scenario again "
                              "with a larger [shear] final_strain.");
}

/// A checkpoint in a test's folder without its tracker cannot continue the
/// test (its summary would lack what was tracked up to it), and run on as a
/// plain state it would write beside the test's files: refused, saying
/// where the test goes on from.
void refuse_untracked(const ResumeOptions& o, const ProtocolImage& p) {
  const std::string dir = folder_of(o.checkpoint);
  if (!is_test_folder(dir)) return;
  const std::string ck = dir + "/checkpoint.brc";
  std::error_code ec;
  // The spec of a planned test lies in the plan's specs/ (app/plan.hpp).
  const fs::path spec = fs::path(dir).parent_path() / "specs" / (p.spec.name + ".json");
  const std::string again = "run the test again: breccia run --test " +
                            (fs::exists(spec, ec) ? spec.string() : std::string("SPEC"));
  const bool resumable = fs::exists(ck, ec) && fs::exists(tracker_path(ck), ec);
  std::string why = o.checkpoint + ": ";
  if (fs::path(o.checkpoint).filename() != "checkpoint.brc")
    why += "not the point the test " + p.spec.name + " in " + dir + " goes on from (that is its checkpoint.brc, " +
           "with checkpoint.json beside it; peak.brc is the state at the peak, for the figures): " +
           (resumable ? "to go on with the test, breccia resume " + ck : again);
  else
    why += "its tracker " + tracker_path(o.checkpoint) + " is missing, so the test " + p.spec.name +
           " cannot go on in " + dir + ": " + again;
  throw std::invalid_argument(why + " (to run the state on by itself, copy it out of the test's folder)");
}

Stage parse_stage(const std::string& s) {
  if (s == "compaction") return Stage::compaction;
  if (s == "shear") return Stage::shear;
  return Stage::done;
}

/// A biaxial test: its own step (boundary control, stage changes) until the
/// stage or step count is reached; the blob is re-encoded as it goes.
void advance_test(World& w, std::string& protocol_blob, const ResumeOptions& o, const std::string& out) {
  const ProtocolImage p = decode_protocol(protocol_blob);
  BiaxialTest t(p.spec, std::move(w), p.state);
  const Stage until = o.until_stage.empty() ? Stage::done : parse_stage(o.until_stage);
  const std::int64_t end = o.steps_given ? t.world().step + o.steps : INT64_MAX;
  auto blob = [&] { return encode_protocol({t.spec(), t.state(), p.shear}); };
  while (t.world().step < end && static_cast<int>(t.state().stage) < static_cast<int>(until) &&
         t.state().stage != Stage::done && !(t.state().stage == Stage::shear && !p.shear)) {
    t.step();
    if (o.checkpoint_every > 0 && t.world().step % o.checkpoint_every == 0)
      save_checkpoint(out + "/checkpoint.brc", t.world(), blob());
  }
  std::printf("stage: %s, axial strain %.5f\n", stage_name(t.state().stage), t.axial_strain());
  protocol_blob = blob();
  w = std::move(t.world());
}

/// Advances the resumed state. Only plain steps for now; a protocol-aware
/// driver (--until-stage, from the blob) slots in here and updates the blob.
void advance(World& w, std::string& protocol_blob, const ResumeOptions& o, const std::string& out) {
  const std::int64_t end = w.step + o.steps;
  while (w.step < end) {
    std::int64_t n = end - w.step;
    if (o.checkpoint_every > 0) n = std::min(n, o.checkpoint_every - w.step % o.checkpoint_every);
    step_world(w, n);
    if (o.checkpoint_every > 0 && w.step % o.checkpoint_every == 0 && w.step < end)
      save_checkpoint(out + "/checkpoint.brc", w, protocol_blob);
  }
}

/// A campaign grain's checkpoint (with its tracker): the crush goes on in its
/// own folder, as a biaxial campaign test does.
int resume_crush_grain(const ResumeOptions& o, const LoadedCheckpoint& c, const CrushImage& img) {
  if (o.out_given)
    throw std::invalid_argument("--out: " + o.checkpoint + " is a campaign grain's checkpoint; it goes on in its "
                                "own folder");
  const std::string dir = folder_of(o.checkpoint);
  const TestFolderLock lock(dir);
  TestControl ctl;
  ctl.resume_from = o.checkpoint;
  if (o.steps_given) ctl.stop_at_step = c.world.step + o.steps;
  install_stop_handlers();
  const TestResult r = run_crush_test(img.spec, dir, o.threads > 0 ? o.threads : c.world.config.threads,
                                      o.checkpoint_every, {}, {}, kRecordCheckpointEvery, ctl);
  if (!r.paused_at.empty()) {
    std::printf("%s: stopped at step %lld; to go on:\n  breccia resume %s\nstate_hash=%s\n", r.name.c_str(),
                static_cast<long long>(r.steps), r.paused_at.c_str(), r.state_hash.c_str());
    return stop_exit_code();
  }
  print_crush_result(r);
  std::printf("state_hash=%s\n", r.state_hash.c_str());
  // The last grain of a stopped campaign to finish completes its tables.
  const std::string campaign = fs::path(r.dir).parent_path().string();
  if (!campaign.empty() && !fs::exists(campaign + "/crush.csv") && complete_table3(campaign))
    std::printf("every grain of %s is crushed: %s/crush.md, %s/crush.csv\n", campaign.c_str(), campaign.c_str(),
                campaign.c_str());
  return 0;
}

/// A crush's checkpoint (format/crush_blob.hpp): a finished crush is refused,
/// a campaign grain goes on in its folder, a grain's checkpoint without its
/// tracker is refused (its summary would lack what was tracked), and any
/// other crush runs to its end (or --steps more) into final.brc beside it
/// (or in --out), over nothing unasked.
int resume_crush(const ResumeOptions& o, LoadedCheckpoint& c) {
  const CrushImage img = decode_crush(c.protocol_blob);
  const std::string dir = folder_of(o.checkpoint);
  std::error_code ec;
  const bool tracked = fs::exists(tracker_path(o.checkpoint), ec);
  if (img.state.stage == CrushStage::done || fs::exists(dir + "/summary.json", ec))
    throw std::invalid_argument(o.checkpoint + ": the crush " + img.spec.base.name + " is finished (" +
                                (img.state.stage == CrushStage::done ? crush_end_name(img.state.end)
                                                                     : "summary.json written") +
                                " at step " + std::to_string(c.world.step) + "): there is nothing to resume");
  if (!o.until_stage.empty()) throw std::invalid_argument("--until-stage: not for a crush (use --steps N)");
  if (o.dump_every > 0)
    throw std::invalid_argument("--dump-every: not for a crush (export its state: breccia export FILE --vtk DIR)");
  if (tracked) return resume_crush_grain(o, c, img);
  if (fs::exists(dir + "/curve.csv", ec) || fs::exists(dir + "/spec.json", ec))
    throw std::invalid_argument(o.checkpoint + ": a checkpoint in the folder of the grain " + img.spec.base.name +
                                " without its tracker " + tracker_path(o.checkpoint) +
                                ": run the grain again (breccia run --test SPEC), or copy the state out of its folder");
  const std::string out = o.out_given ? o.out : dir;
  for (const std::string& f : {out + "/final.brc", out + "/checkpoint.brc"})
    if (!o.force && fs::exists(f, ec) && (f.ends_with("final.brc") || o.checkpoint_every > 0))
      throw std::invalid_argument(f + " exists: add --force to write over it, or choose another --out");
  if (o.threads > 0) c.world.config.threads = o.threads;
  CrushTest t(img.spec, std::move(c.world), img.state);
  const std::int64_t end = o.steps_given ? t.world().step + o.steps : INT64_MAX;
  auto blob = [&] { return encode_crush({t.spec(), t.state()}); };
  fs::create_directories(out);
  while (!t.done() && t.world().step < end) {
    t.step();
    if (o.checkpoint_every > 0 && t.world().step % o.checkpoint_every == 0)
      save_checkpoint(out + "/checkpoint.brc", t.world(), blob());
  }
  save_checkpoint(out + "/final.brc", t.world(), blob());
  std::printf("crush %s: %s, peak %.6g N/m, now step %lld: %s/final.brc\nstate_hash=%s\n",
              t.spec().base.name.c_str(), t.done() ? crush_end_name(t.state().end) : "loading",
              t.state().peak_force, static_cast<long long>(t.world().step), out.c_str(),
              hash_hex(state_hash(t.world())).c_str());
  return 0;
}

/// An oedometer test's checkpoint (format/oedometer_blob.hpp): a finished
/// test is refused; a campaign test (its tracker beside it) goes on in its
/// folder as a biaxial one does; any other runs to its end (or --steps
/// more) into final.brc beside it (or in --out), over nothing unasked.
int resume_oedometer(const ResumeOptions& o, LoadedCheckpoint& c) {
  const OedometerImage img = decode_oedometer(c.protocol_blob);
  const std::string dir = folder_of(o.checkpoint);
  std::error_code ec;
  const std::size_t stages = oedometer_targets(img.spec.settings).size();
  if (img.state.stage >= static_cast<int>(stages) || fs::exists(dir + "/summary.json", ec))
    throw std::invalid_argument(o.checkpoint + ": the oedometer test " + img.spec.base.name +
                                " is finished (step " + std::to_string(c.world.step) + "): there is nothing to resume");
  if (!o.until_stage.empty()) throw std::invalid_argument("--until-stage: not for an oedometer test (use --steps N)");
  if (o.dump_every > 0)
    throw std::invalid_argument("--dump-every: not for an oedometer test (export its state: breccia export FILE --vtk DIR)");
  if (fs::exists(tracker_path(o.checkpoint), ec)) {
    if (o.out_given)
      throw std::invalid_argument("--out: " + o.checkpoint + " is a campaign test's checkpoint; it goes on in its "
                                  "own folder");
    const TestFolderLock lock(dir);
    TestControl ctl;
    ctl.resume_from = o.checkpoint;
    if (o.steps_given) ctl.stop_at_step = c.world.step + o.steps;
    install_stop_handlers();
    const TestResult r = run_oedometer_test(img.spec, dir, o.threads > 0 ? o.threads : c.world.config.threads,
                                            o.checkpoint_every, {}, {}, kRecordCheckpointEvery, ctl);
    if (!r.paused_at.empty()) {
      std::printf("%s: stopped at step %lld; to go on:\n  breccia resume %s\nstate_hash=%s\n", r.name.c_str(),
                  static_cast<long long>(r.steps), r.paused_at.c_str(), r.state_hash.c_str());
      return stop_exit_code();
    }
    print_oedometer_result(r);
    std::printf("state_hash=%s\n", r.state_hash.c_str());
    const std::string campaign = fs::path(r.dir).parent_path().string();
    if (!campaign.empty() && !fs::exists(campaign + "/oedometer.csv") && complete_table3(campaign))
      std::printf("every test of %s is done: %s/oedometer.md\n", campaign.c_str(), campaign.c_str());
    return 0;
  }
  if (fs::exists(dir + "/stages.csv", ec) || fs::exists(dir + "/spec.json", ec))
    throw std::invalid_argument(o.checkpoint + ": a checkpoint in the folder of the test " + img.spec.base.name +
                                " without its tracker " + tracker_path(o.checkpoint) +
                                ": run the test again (breccia run --test SPEC), or copy the state out of its folder");
  const std::string out = o.out_given ? o.out : dir;
  if (!o.force && fs::exists(out + "/final.brc", ec))
    throw std::invalid_argument(out + "/final.brc exists: add --force to write over it, or choose another --out");
  if (o.threads > 0) c.world.config.threads = o.threads;
  OedometerTest t(img.spec, std::move(c.world), img.state);
  const std::int64_t end = o.steps_given ? t.world().step + o.steps : INT64_MAX;
  auto blob = [&] { return encode_oedometer({t.spec(), t.state()}); };
  fs::create_directories(out);
  while (!t.done() && t.world().step < end) {
    t.step();
    if (o.checkpoint_every > 0 && t.world().step % o.checkpoint_every == 0)
      save_checkpoint(out + "/checkpoint.brc", t.world(), blob());
  }
  save_checkpoint(out + "/final.brc", t.world(), blob());
  std::printf("oedometer %s: stage %d of %zu, now step %lld: %s/final.brc\nstate_hash=%s\n",
              t.spec().base.name.c_str(), t.state().stage, stages, static_cast<long long>(t.world().step),
              out.c_str(), hash_hex(state_hash(t.world())).c_str());
  return 0;
}

int run_resume(const ResumeOptions& o) {
  LoadedCheckpoint c = load_checkpoint(o.checkpoint);
  if (is_crush_blob(c.protocol_blob)) return resume_crush(o, c);
  if (is_oedometer_blob(c.protocol_blob)) return resume_oedometer(o, c);
  if (c.protocol_blob.rfind("BIAX", 0) == 0) {
    const ProtocolImage p = decode_protocol(c.protocol_blob);
    refuse_finished(o, c, p);
    std::error_code ec;
    if (fs::exists(tracker_path(o.checkpoint), ec)) return resume_campaign_test(o, c, p);
    refuse_untracked(o, p);
  }
  if (!o.until_stage.empty() && c.protocol_blob.rfind("BIAX", 0) != 0)
    throw std::invalid_argument("--until-stage needs a biaxial test checkpoint");
  // Beside the checkpoint unless told otherwise, and over nothing unasked.
  const std::string out = o.out_given ? o.out : folder_of(o.checkpoint);
  std::error_code ec;
  std::vector<std::string> writes{out + "/final.brc"};
  if (o.checkpoint_every > 0) writes.push_back(out + "/checkpoint.brc");
  for (const std::string& f : writes)
    if (!o.force && fs::exists(f, ec))
      throw std::invalid_argument(f + " exists: add --force to write over it, or choose another --out");
  if (o.threads > 0) c.world.config.threads = o.threads;
  std::filesystem::create_directories(out);
  if (c.protocol_blob.rfind("BIAX", 0) == 0) advance_test(c.world, c.protocol_blob, o, out);
  else advance(c.world, c.protocol_blob, o, out);
  save_checkpoint(out + "/final.brc", c.world, c.protocol_blob);
  std::printf("resumed %s at step %lld, now step %lld: %s/final.brc\n", o.checkpoint.c_str(),
              static_cast<long long>(c.info.step), static_cast<long long>(c.world.step), out.c_str());
  std::printf("state_hash=%s\n", hash_hex(state_hash(c.world)).c_str());
  return 0;
}

}  // namespace

void add_resume(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("resume", "continue a run from a checkpoint");
  auto o = std::make_shared<ResumeOptions>();
  cmd->add_option("checkpoint", o->checkpoint, "checkpoint (.brc)")->required()->check(CLI::ExistingFile);
  auto* steps = cmd->add_option("--steps", o->steps, "steps to run (biaxial test default: to its end)")
                    ->check(non_negative_integer());
  cmd->add_option("--until-stage", o->until_stage, "biaxial test: run until this stage begins")
      ->check(CLI::IsMember({"shear", "done"}))
      ->excludes(steps);
  auto* out = cmd->add_option("--out", o->out, "output folder for final.brc (default: the checkpoint's folder; not "
                              "for a campaign test's checkpoint: it goes on in its own folder)");
  cmd->add_flag("--force", o->force, "write over an existing OUT/final.brc (and OUT/checkpoint.brc)");
  cmd->add_option("--checkpoint-every", o->checkpoint_every, "also write OUT/checkpoint.brc every N steps")
      ->check(non_negative_integer());
  cmd->add_option("--dump-every", o->dump_every, "a campaign test: VTK every N steps into its vtk/ (as run)")
      ->check(non_negative_integer());
  cmd->add_option("--threads", o->threads, "OpenMP threads (default: as saved)")->check(CLI::Range(1, 256));
  cmd->callback([o, steps, out, &exit_code] {
    o->steps_given = steps->count() > 0;
    o->out_given = out->count() > 0;
    exit_code = run_resume(*o);
  });
}

}  // namespace breccia::cli
