// One oedometer test run into its folder (docs/outputs.md, "An oedometer
// test"): stages.csv (one row per stage's end), grading.csv (each stage's
// grading curve), curve.csv (the platens and the void ratio every few
// hundred steps), breaks.csv, summary.json (the stages, the yield stress,
// C_c and C_s) and final.brc; with the same checkpoints, resume, run record
// and progress as a biaxial test (app/campaign.hpp's run_test).
#pragma once
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "app/campaign.hpp"
#include "measure/compression.hpp"
#include "protocol/oedometer.hpp"

namespace breccia {

/// Runs one oedometer test to its end (or to control.stop_at_step, or a stop
/// request), writing into `dir`; `on_progress(Stage::shear, fraction)` now
/// and then. The arguments mean what they mean for run_test; a resumed test
/// reads DIR/checkpoint.brc's protocol blob (format/oedometer_blob.hpp) and
/// DIR/checkpoint.json.
TestResult run_oedometer_test(const OedometerSpec& spec, const std::string& dir, int threads,
                              std::int64_t checkpoint_every, const std::function<void(Stage, double)>& on_progress,
                              const std::string& record_path = {},
                              std::int64_t record_checkpoint_every = kRecordCheckpointEvery,
                              const TestControl& control = {});

/// The e-log sigma_v analysis of the recorded stages: loading (stage 0 on)
/// and unloading points at their measured platen stress.
CompressionCurve analyse_stages(const std::vector<OedometerRecord>& records);

/// stages.csv's and curve.csv's headers (docs/outputs.md).
const char* oedometer_stages_header();
const char* oedometer_curve_header();

/// The stages as summary.json's "stages" array.
nlohmann::ordered_json stages_json(const std::vector<OedometerRecord>& records);

}  // namespace breccia
