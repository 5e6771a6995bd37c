// One home per parameter: dt has one range, said the same way by every entry
// (scenario, checkpoint, protocol); physics and run options are validated
// apart; a restored test takes dt from its world, never from the spec's copy;
// a scenario's simulation.threads and simd reach the spec a test runs.
#include <doctest/doctest.h>

#include <string>

#include "format/checkpoint.hpp"
#include "app/scenario.hpp"
#include "protocol/assembly.hpp"
#include "protocol/biaxial.hpp"
#include "step/config.hpp"

using namespace breccia;

namespace {

std::string scenario_error(const std::string& toml) {
  try {
    parse_scenario(toml, "t.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return {};
}

BiaxialSpec tiny_spec() {
  BiaxialSpec s = paper_spec('A', 1e6);
  s.generation.count = 12;
  return s;
}

}  // namespace

TEST_CASE("dt has one range, [1e-12, 1] s, stated by every validator") {
  CHECK(dt_error(1e-12).empty());
  CHECK(dt_error(1.0).empty());
  CHECK(dt_error(3.2e-4).empty());
  for (const double bad : {0.0, -1e-4, 0.99e-12, 1.0000001, 1e300}) {
    CAPTURE(bad);
    CHECK(dt_error(bad).find("is outside the accepted range [1e-12, 1] s") != std::string::npos);
  }
  // The scenario key.
  CHECK(scenario_error("[series.A]\ndt = 2.0\n").find("[1e-12, 1] s") != std::string::npos);
  CHECK(scenario_error("[series.A]\ndt = 1e-13\n").find("[1e-12, 1] s") != std::string::npos);
  CHECK(scenario_error("[series.A]\ndt = 1e-12\n").empty());  // the old scenario range stopped at 1e-9
  // A world that would be checkpointed (and a checkpoint read back).
  World w;
  w.config.dt = 2.0;
  CHECK(validate_world(w) == "config.dt = 2 s is outside the accepted range [1e-12, 1] s");
  w.config.dt = 1e-4;
  CHECK(validate_world(w).empty());
  // A spec a test is built from.
  BiaxialSpec s = tiny_spec();
  s.step.dt = 5.0;
  CHECK_THROWS_WITH_AS(validate_spec(s), doctest::Contains("simulation.dt = 5 s is outside the accepted range [1e-12, 1] s"),
                       std::invalid_argument);
}

TEST_CASE("physics and run options are validated apart, each naming its field") {
  StepConfig c;
  CHECK(physics_error(c).empty());
  CHECK(run_options_error(c).empty());
  c.threads = 0;
  CHECK(physics_error(c).empty());  // a run option is no physics error
  CHECK(run_options_error(c) == "threads = 0 must be in 1..1024");
  c.threads = 2;
  c.damp_t = -1.0;
  CHECK(run_options_error(c).empty());
  CHECK(physics_error(c) == "damp_t = -1 1/s must be finite and >= 0");
  World w;
  w.config.threads = 5000;
  CHECK(validate_world(w) == "config.threads = 5000 must be in 1..1024");
}

TEST_CASE("a scenario's simulation.threads and simd reach the spec its tests run") {
  const Scenario sc = parse_scenario("[simulation]\nthreads = 2\nsimd = \"scalar\"\n", "t.toml");
  for (const char series : {'A', 'B'}) {
    const BiaxialSpec s = sc.test_spec(series, sc.sigma3_mpa.front(), 0);
    CHECK(s.step.threads == 2);
    CHECK(s.step.simd == SimdLevel::scalar);
  }
}

TEST_CASE("a restored test takes dt and the run options from its world, not from the spec's copy") {
  const BiaxialSpec spec = tiny_spec();
  BiaxialTest fresh(spec);
  World w = fresh.world();
  w.config.dt = 0.5 * spec.step.dt;  // as a checkpoint whose world differs from its blob's spec
  w.config.threads = 3;
  const BiaxialTest restored(spec, std::move(w), fresh.state());
  CHECK(restored.spec().step.dt == 0.5 * spec.step.dt);
  CHECK(restored.spec().step.threads == 3);
  CHECK(restored.world().config.dt == 0.5 * spec.step.dt);
}
