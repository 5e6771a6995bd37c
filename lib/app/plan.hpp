// A campaign as units of work (docs/cluster.md): one self-contained spec file
// per test and a plan manifest, so that each test can run anywhere (a thread
// of `breccia run`, a Snakemake job, a SLURM array task) and `breccia merge`
// builds the campaign's tables from the tests that are complete.
//
// A plan folder DIR holds DIR/plan.json (the manifest), DIR/tests.txt (the
// spec files in plan order, one a line: SLURM array index k is line k+1) and
// DIR/specs/NAME.json; each test runs into DIR/NAME.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "app/scenario.hpp"

namespace breccia {

/// One test of a plan. `spec` is the resolved BiaxialSpec the test runs with;
/// in the spec file it is stored bit-exact as a protocol blob (the format of a
/// checkpoint's blob, lib/format/protocol_blob.hpp), with a readable copy beside it.
struct PlannedTest {
  std::string name;                ///< e.g. "B_1MPa", "B_1MPa_s2": also the output folder's name
  char series = 'A';               ///< 'A', 'B', 'I' (B-inf)
  double sigma3_mpa = 0.0;
  int seed_index = 0;              ///< 0-based sample index
  std::uint64_t seed = 0;          ///< the generation seed
  bool shear = true;               ///< false: stop after compaction
  std::int64_t checkpoint_every = 0;  ///< steps between checkpoints (0: only at the end)
  BiaxialSpec spec;
  std::string blob;                ///< encode_protocol of the spec (what the test runs)
  std::string spec_hash;           ///< XXH3-64 of `blob`, "0x" + 16 hex digits
  // The campaign the test belongs to, and the build that planned it.
  std::string scenario_name;
  bool quick = false;
  std::string scenario_hash;
  std::string layout_hash;         ///< the state layout of the planning build (lib/format/checkpoint.hpp)
  std::string version;             ///< breccia version of the planning build
  /// A single-grain crush (app/crush_plan.hpp) rather than a biaxial test:
  /// `crush` is what it runs, `blob` its crush blob (format/crush_blob.hpp),
  /// `spec` is crush.base and `seed_index` its grain index.
  bool is_crush = false;
  CrushSpec crush;
  /// An oedometer test (app/oedometer_plan.hpp): `oedometer` is what it runs,
  /// `blob` its oedometer blob (format/oedometer_blob.hpp), `spec` is oedometer.base.
  bool is_oedometer = false;
  OedometerSpec oedometer;
};

struct Plan {
  std::string scenario_name;
  bool quick = false;
  std::string scenario_hash, layout_hash, version;
  std::vector<PlannedTest> tests;  ///< in campaign order: series, sigma3, seed
};

/// XXH3-64 over the resolved specs of the scenario's three series, what it
/// shears and whether it is quick: the physics of the campaign. Not the name,
/// the list of series, pressures or seeds (a campaign split over machines has
/// one hash), nor the SIMD level or threads (the bits do not depend on them).
std::string scenario_hash(const Scenario& sc);

/// The tests of a scenario, in the order `run_campaign` runs them.
Plan make_plan(const Scenario& sc);

/// Stamps a planned test with its plan's identity (scenario, quick flag,
/// scenario and layout hashes, version) and the hash of its blob: what a spec
/// file and a merge check it by, the same for every test kind.
void stamp_plan_identity(PlannedTest& t, const Plan& p);

/// Writes DIR/specs/NAME.json for each test, DIR/tests.txt and DIR/plan.json
/// (each file replaced atomically). Refuses a DIR whose plan.json is of
/// another scenario or build unless `force`.
void write_plan(const Plan& plan, const std::string& dir, bool force = false);

/// The text of a test's spec file.
std::string test_spec_json(const PlannedTest& t);

/// Reads a spec file; throws std::runtime_error naming the file and what is
/// wrong (not a spec, a damaged blob, a spec hash that does not match).
PlannedTest read_test_spec(const std::string& path);

/// Reads DIR/plan.json and every spec it lists.
Plan read_plan(const std::string& dir);

/// This build's identity as written in plans and summaries.
std::string build_layout_hash();
std::string build_version();

}  // namespace breccia
