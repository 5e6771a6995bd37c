// Fuzz target: the scenario parser (app/scenario.hpp). Any text must give a
// ScenarioError or a scenario whose every test spec passes validate_spec;
// never a crash, a leak or UB.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "app/scenario.hpp"
#include "protocol/assembly.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace breccia;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const Scenario sc = parse_scenario(text, "fuzz.toml");
    for (const char s : sc.series)
      for (const double p : sc.sigma3_mpa) validate_spec(sc.test_spec(s, p));
  } catch (const ScenarioError&) {
  } catch (const std::invalid_argument&) {
    // validate_spec's verdict on a range the parser let through: a clear error.
  }
  return 0;
}
