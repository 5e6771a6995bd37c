#include "app/oedometer_plan.hpp"

#include <set>
#include <stdexcept>

#include "app/json_file.hpp"
#include "app/path_name.hpp"
#include "format/oedometer_blob.hpp"

namespace breccia {

OedometerSpec oedometer_test_spec(const Scenario& sc, char series, int seed_index) {
  OedometerSpec s;
  s.base = sc.series_spec(series);
  s.base.generation.seed += static_cast<std::uint64_t>(seed_index);
  s.settings = sc.oedometer;
  s.seed_index = seed_index;
  const bool numbered = sc.seeds > 1 || sc.first_seed > 0;
  s.base.name = std::string(series_name(series)) + "_oedometer" +
                (numbered ? "_s" + std::to_string(seed_index + 1) : std::string());
  return s;
}

std::string oedometer_settings_bytes(const OedometerSettings& s) { return encode_oedometer_settings(s); }

Plan make_oedometer_plan(const Scenario& sc) {
  Plan p;
  p.scenario_name = sc.name;
  p.quick = sc.quick;
  p.scenario_hash = scenario_hash(sc);
  p.layout_hash = build_layout_hash();
  p.version = build_version();
  if (const std::string why = repeated_series(sc.series); !why.empty())
    throw std::invalid_argument("the campaign's series: " + why);
  for (const char se : sc.series)
    for (int k = 0; k < sc.seeds; ++k) {
      PlannedTest t;
      const OedometerSpec spec = oedometer_test_spec(sc, se, sc.first_seed + k);
      t.is_oedometer = true;
      t.blob = encode_oedometer({spec, OedometerState{}});
      // Both paths (a campaign's thread, a spec file) run the decoded spec.
      t.oedometer = decode_oedometer(t.blob).spec;
      t.spec = t.oedometer.base;
      t.name = spec.base.name;
      if (const std::string fault = path_name_fault(t.name); !fault.empty())
        throw std::invalid_argument(path_name_error("test name", t.name, fault));
      t.series = se;
      t.seed_index = sc.first_seed + k;
      t.seed = spec.base.generation.seed;
      // (The series' unused pressure: the stages are the spec's.)
      t.sigma3_mpa = spec.base.compaction.sigma3 / 1e6;
      t.checkpoint_every = sc.checkpoint_every;
      stamp_plan_identity(t, p);
      p.tests.push_back(std::move(t));
    }
  return p;
}

void add_oedometer_spec_json(nlohmann::ordered_json& j, const PlannedTest& t) {
  const OedometerSettings& s = t.oedometer.settings;
  std::vector<double> mpa;
  for (const double v : oedometer_targets(s)) mpa.push_back(v / 1e6);
  j["test"] = "oedometer";
  j["oedometer"] = {{"stage_stresses_mpa", mpa},         {"unload_to_mpa", s.unload_to / 1e6},
                    {"tolerance", s.tolerance},           {"balance", s.balance},
                    {"min_stage_steps", s.min_stage_steps}, {"max_stage_steps", s.max_stage_steps},
                    {"sieves", s.sieves}};
}

void check_oedometer_spec_fields(const JsonFields& f, const PlannedTest& t) {
  auto differ = [&](const char* field, const std::string& file, const std::string& blob) {
    f.fail(field, file + " differs from the protocol_blob's " + blob + " (the file was edited: plan again)");
  };
  if (f.string("test") != "oedometer") differ("test", "\"" + f.string("test") + "\"", "\"oedometer\"");
  if (t.seed_index != t.oedometer.seed_index)
    differ("seed_index", std::to_string(t.seed_index), std::to_string(t.oedometer.seed_index));
}

}  // namespace breccia
