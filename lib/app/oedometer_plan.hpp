// An oedometer campaign as units of work (lib/app/plan.hpp): one planned test
// per series and seed, named <series>_oedometer (or <series>_oedometer_s<k>
// when its samples are numbered), each with the series' generation seed + k,
// so that any test can run anywhere, alone (`breccia run --test`), and the
// campaign merges the same.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "app/plan.hpp"

namespace breccia {

/// The spec of the test of `series` and sample `seed_index` (0-based).
OedometerSpec oedometer_test_spec(const Scenario& sc, char series, int seed_index);

/// The tests of an oedometer scenario: series in order, seeds in order.
Plan make_oedometer_plan(const Scenario& sc);

/// The settings' bytes for the scenario hash.
std::string oedometer_settings_bytes(const OedometerSettings& s);

/// An oedometer test's own fields of its spec file: test and its stages.
void add_oedometer_spec_json(nlohmann::ordered_json& j, const PlannedTest& t);

class JsonFields;
/// Refuses (std::runtime_error naming the file and field) a spec file whose
/// test is not "oedometer".
void check_oedometer_spec_fields(const JsonFields& f, const PlannedTest& t);

}  // namespace breccia
