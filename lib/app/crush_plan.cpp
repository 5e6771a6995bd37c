#include "app/crush_plan.hpp"

#include <cstdio>

#include "app/json_file.hpp"
#include "format/crush_blob.hpp"
#include "format/file_io.hpp"

namespace breccia {

CrushSpec crush_test_spec(const Scenario& sc, int size_index, int grain_index) {
  CrushSpec s;
  s.base = sc.series_spec(sc.crush.series);
  s.settings = sc.crush.settings;
  s.diameter = sc.crush.diameters.at(static_cast<std::size_t>(size_index));
  s.size_index = size_index;
  s.grain_index = grain_index;
  // Names sort by size, then grain: the grain number padded to the count's width.
  const int width = static_cast<int>(std::to_string(sc.crush.grains).size());
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s_d%gm_g%0*d", series_name(sc.crush.series), s.diameter, width, grain_index + 1);
  s.base.name = buf;
  return s;
}

std::string crush_settings_bytes(const CrushSettings& s) { return encode_crush_settings(s); }

Plan make_crush_plan(const Scenario& sc) {
  Plan p;
  p.scenario_name = sc.name;
  p.quick = sc.quick;
  p.scenario_hash = scenario_hash(sc);
  p.layout_hash = build_layout_hash();
  p.version = build_version();
  for (int d = 0; d < static_cast<int>(sc.crush.diameters.size()); ++d)
    for (int k = 0; k < sc.crush.grains; ++k) {
      PlannedTest t;
      t.is_crush = true;
      const CrushSpec spec = crush_test_spec(sc, d, k);
      t.blob = encode_crush({spec, CrushState{}});
      // Both paths (a campaign's thread, a spec file) run the decoded spec.
      t.crush = decode_crush(t.blob).spec;
      t.spec = t.crush.base;
      t.name = spec.base.name;
      t.series = sc.crush.series;
      // Which test it is, in the fields a spec file is checked by against its
      // blob: the series' seed and (unused) pressure; the grain's own seed is
      // crush_seed of it (its summary's grain_seed).
      t.seed_index = k;
      t.seed = spec.base.generation.seed;
      t.sigma3_mpa = spec.base.compaction.sigma3 / 1e6;
      t.checkpoint_every = sc.checkpoint_every;
      stamp_plan_identity(t, p);
      p.tests.push_back(std::move(t));
    }
  return p;
}

void add_crush_spec_json(nlohmann::ordered_json& j, const PlannedTest& t) {
  const CrushSpec& c = t.crush;
  const CrushSettings& s = c.settings;
  j["test"] = "crush";
  j["size_index"] = c.size_index;
  j["grain_index"] = c.grain_index;
  j["diameter_m"] = c.diameter;
  j["crush"] = {{"platen_speed_m_s", s.platen_speed},   {"speed_fraction", s.speed_fraction},
                {"platen_friction", s.platen_friction}, {"force_drop", s.force_drop},
                {"split_fraction", s.split_fraction},
                {"max_displacement", s.max_displacement}, {"dt_fraction", s.dt_fraction},
                {"sample_every", s.sample_every},       {"orientation", s.random_orientation ? "random" : "rest"},
                {"quasi_static_speed_m_s", crush_speed(c)}};
}

void check_crush_spec_fields(const JsonFields& f, const PlannedTest& t) {
  const CrushSpec& c = t.crush;
  auto differ = [&](const char* field, const std::string& file, const std::string& blob) {
    f.fail(field, file + " differs from the protocol_blob's " + blob + " (the file was edited: plan again)");
  };
  if (f.string("test") != "crush") differ("test", "\"" + f.string("test") + "\"", "\"crush\"");
  const std::int64_t size = f.integer("size_index", 0, INT32_MAX), grain = f.integer("grain_index", 0, INT32_MAX);
  if (size != c.size_index) differ("size_index", std::to_string(size), std::to_string(c.size_index));
  if (grain != c.grain_index) differ("grain_index", std::to_string(grain), std::to_string(c.grain_index));
  if (t.seed_index != c.grain_index) differ("seed_index", std::to_string(t.seed_index), std::to_string(c.grain_index));
  const double d = f.number("diameter_m", 0.0, 1e300);
  if (d != c.diameter) differ("diameter_m", std::to_string(d), std::to_string(c.diameter));
}

}  // namespace breccia
