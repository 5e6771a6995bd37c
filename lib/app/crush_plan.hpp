// A crush campaign as units of work (lib/app/plan.hpp): one planned test per
// grain, named <series>_d<d>m_g<k> (k 1-based), each with its own seed from
// (generation.seed, size index, grain index), so that any grain can run
// anywhere, alone (`breccia run --test`), and the campaign merges the same.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "app/plan.hpp"

namespace breccia {

/// The spec of grain `grain_index` (0-based) of size `size_index`.
CrushSpec crush_test_spec(const Scenario& sc, int size_index, int grain_index);

/// The tests of a crush scenario: sizes in order, grains in order.
Plan make_crush_plan(const Scenario& sc);

/// The settings' bytes for the scenario hash.
std::string crush_settings_bytes(const CrushSettings& s);

/// A crush's own fields of its spec file: test, size and grain, diameter, settings.
void add_crush_spec_json(nlohmann::ordered_json& j, const PlannedTest& t);

class JsonFields;
/// Refuses (std::runtime_error naming the file and field) a crush's spec file
/// whose test, size, grain or diameter is not its blob's.
void check_crush_spec_fields(const JsonFields& f, const PlannedTest& t);

}  // namespace breccia
