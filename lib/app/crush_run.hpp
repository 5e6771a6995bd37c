// One single-grain crush run into its folder (docs/outputs.md, "A crush"):
// curve.csv (force against platen displacement), breaks.csv, summary.json
// (peak force, sigma = F / d, fragments, failure modes), final.brc; with the
// same checkpoints, resume, run record and progress as a biaxial test
// (app/campaign.hpp's run_test).
#pragma once
#include <functional>
#include <string>

#include "app/campaign.hpp"
#include "protocol/crush.hpp"

namespace breccia {

/// Runs one crush to its end (or to control.stop_at_step, or a stop
/// request), writing into `dir`; `on_progress(Stage::shear, fraction)` now
/// and then. The arguments mean what they mean for run_test; a resumed
/// crush reads DIR/checkpoint.brc's protocol blob (format/crush_blob.hpp)
/// and DIR/checkpoint.json.
TestResult run_crush_test(const CrushSpec& spec, const std::string& dir, int threads, std::int64_t checkpoint_every,
                          const std::function<void(Stage, double)>& on_progress, const std::string& record_path = {},
                          std::int64_t record_checkpoint_every = kRecordCheckpointEvery,
                          const TestControl& control = {});

/// curve.csv's header (docs/outputs.md).
const char* crush_curve_header();

/// Steps between curve.csv's rows (besides a row after every step that broke
/// a bond, and one at the end): settings.sample_every, or a closure of d / 5000.
std::int64_t crush_sample_every(const CrushTest& t);

}  // namespace breccia
