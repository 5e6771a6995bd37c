// Scenario files (TOML, parsed with toml++): a campaign of biaxial tests, its
// series and confining pressures, and every parameter of the protocol. Bad
// input gets an error naming the file, the key, the value and the allowed
// range (docs/scenario.md lists every key).
#pragma once
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "protocol/spec.hpp"

namespace breccia {

struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Scenario {
  std::string name = "paper";
  std::vector<char> series{'A', 'B'};
  std::vector<double> sigma3_mpa{0.5, 1.0, 2.0, 4.0};
  bool shear = true;           ///< false: stop after compaction
  BiaxialSpec series_a, series_b;  ///< the spec of each series (sigma3 set per test)
  std::int64_t checkpoint_every = 0;  ///< steps between checkpoints (0: final only)
  bool quick = false;                 ///< made by quick_scenario (a smoke test)

  /// The spec of one test.
  BiaxialSpec test_spec(char series, double sigma3_mpa) const;
};

/// The paper's campaign, as examples/paper.toml spells it out.
Scenario paper_scenario();
/// The same campaign made small and short for a first look and for tests:
/// at most 60 grains, 4x the strain rate, 5 % strain, bond strengths x 0.05.
Scenario quick_scenario(const Scenario& full);

/// Parses TOML text; `origin` names the file in messages. Throws ScenarioError.
Scenario parse_scenario(std::string_view toml_text, const std::string& origin);
Scenario load_scenario(const std::string& path);

/// The embedded paper campaign as TOML text (examples/paper.toml).
std::string_view paper_scenario_toml();

}  // namespace breccia
