// Scenario files (TOML, parsed with toml++): a campaign of biaxial tests, its
// series and confining pressures, and every parameter of the protocol. Bad
// input gets an error naming the file, the key, the value and the allowed
// range (docs/scenario.md lists every key).
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "protocol/crush.hpp"
#include "protocol/oedometer.hpp"
#include "protocol/spec.hpp"

namespace breccia {

struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// What each test of a campaign is: the biaxial test, a single-grain crush,
/// or an oedometer compression.
enum class TestKind : std::uint8_t { biaxial = 0, crush = 1, oedometer = 2 };

/// A crush campaign (`test = "crush"`, the [crush] keys): grains of each
/// diameter, made of one series' material, crushed one by one.
struct CrushCampaign {
  char series = 'B';                          ///< the series the grains are made of
  std::vector<double> diameters{0.1, 0.2, 0.4};  ///< m, one size each, increasing
  int grains = 50;                            ///< grains per size
  CrushSettings settings;
};

struct Scenario {
  std::string name = "paper";
  std::vector<char> series{'A', 'B'};  ///< series codes: 'A', 'B', 'I' (B-inf), protocol/spec.hpp
  std::vector<double> sigma3_mpa{0.5, 1.0, 2.0, 4.0};
  bool shear = true;           ///< false: stop after compaction
  BiaxialSpec series_a, series_b;  ///< the spec of each series (sigma3 set per test)
  BiaxialSpec series_binf;         ///< B with bonds that never break (the control)
  int seeds = 1;                   ///< independent samples per test (generation.seed + k)
  int first_seed = 0;              ///< k of the first sample: a campaign split over runs or machines
  double stiffness_scale = 1.0;    ///< s_k (material.contact_stiffness_scale), applied
  bool scale_bonds = true;         ///< material.scale_bond_stiffness: bonds follow s_k
  std::int64_t checkpoint_every = 0;  ///< steps between checkpoints (0: only at the end)
  bool quick = false;                 ///< made by quick_scenario (a smoke test)
  TestKind test = TestKind::biaxial;  ///< `test`: what each unit of the campaign runs
  CrushCampaign crush;                ///< [crush], for test = "crush"
  /// [oedometer], for test = "oedometer": one test per series and seed.
  OedometerSettings oedometer;

  /// The spec of one test: series code, sigma3 and seed index (0-based),
  /// with its dt derived from its assembly when dt_critical_fraction is set.
  BiaxialSpec test_spec(char series, double sigma3_mpa, int seed_index = 0) const;
  /// The series' spec before sigma3 and the seed are set.
  const BiaxialSpec& series_spec(char series) const;
};

/// The paper's campaign, calibrated, as examples/paper.toml spells it out
/// (docs/model.md section 8, docs/validation.md).
Scenario paper_scenario();
/// The paper's campaign read literally (Tables 1 and 2 as printed):
/// examples/paper_literal.toml.
Scenario paper_literal_scenario();
/// The same campaign made small and short for a first look and for tests:
/// at most 60 grains, 4x the strain rate, 5 % strain, bond strengths x 0.05;
/// a crush campaign: at most 8 grains of each size, nothing else changed;
/// an oedometer campaign: at most 40 grains, the stages one per doubling up
/// to 16 x the first, each capped at 20000 steps, the tolerances relaxed.
Scenario quick_scenario(const Scenario& full);

/// "1MPa", "0.5MPa": a confining pressure as a test's name spells it (%g).
std::string sigma3_label(double sigma3_mpa);
/// A test's name: "B_1MPa", or "B_1MPa_s2" when its samples are numbered
/// (seed_index 0-based). It names the test's folder.
std::string test_name(char series, double sigma3_mpa, int seed_index, bool numbered);
/// Test names must not collide (each is a folder). Why this list would make
/// two tests of one name, or "": a series given twice.
std::string repeated_series(const std::vector<char>& series);
/// The same for confining pressures: one given twice, or two that
/// sigma3_label cannot tell apart (equal in 6 significant digits), which are
/// refused rather than named with more digits, since a name is meant to be read.
std::string sigma3_clash(const std::vector<double>& sigma3_mpa);

/// Largest scenario file read, bytes (the paper's is 3 KB): a scenario is
/// read whole, so a larger file, or one that is not a regular file (a
/// directory, a device such as /dev/zero, a fifo), is refused unread.
inline constexpr std::uint64_t kMaxScenarioBytes = std::uint64_t{1} << 20;

/// The text of a scenario file; FileError when it cannot be read or breaks
/// the rules of kMaxScenarioBytes.
std::string read_scenario_text(const std::string& path);

/// Parses TOML text; `origin` names the file in messages. Throws ScenarioError.
Scenario parse_scenario(std::string_view toml_text, const std::string& origin);
Scenario load_scenario(const std::string& path);

/// The embedded paper campaigns as TOML text (examples/paper.toml,
/// examples/paper_literal.toml).
std::string_view paper_scenario_toml();
std::string_view paper_literal_scenario_toml();

}  // namespace breccia
