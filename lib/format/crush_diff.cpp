#include "format/crush_diff.hpp"

#include <cstdio>
#include <vector>

#include "format/crush_blob.hpp"
#include "format/file_io.hpp"
#include "format/protocol_blob.hpp"

namespace breccia {
namespace {

std::string text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
std::string text(std::int64_t v) { return std::to_string(v); }
std::string text(int v) { return std::to_string(v); }
std::string text(bool v) { return v ? "true" : "false"; }

struct Items {
  std::vector<std::string> v;
  template <class T>
  void add(const char* name, const T& a, const T& b) {
    const std::string x = text(a), y = text(b);
    if (x != y) v.push_back(std::string(name) + " (" + x + " -> " + y + ")");
  }
  void add_text(const char* name, const std::string& x, const std::string& y) {
    if (x != y) v.push_back(std::string(name) + " (" + x + " -> " + y + ")");
  }
};

void state_items(Items& it, const CrushState& a, const CrushState& b) {
  it.add_text("state.stage", a.stage == CrushStage::done ? "done" : "loading",
              b.stage == CrushStage::done ? "done" : "loading");
  it.add_text("state.end", crush_end_name(a.end), crush_end_name(b.end));
  it.add("state.steps", a.steps, b.steps);
  it.add("state.gap0 (m)", a.gap0, b.gap0);
  it.add("state.speed (m/s)", a.speed, b.speed);
  it.add("state.peak_force (N/m)", a.peak_force, b.peak_force);
  it.add("state.peak_displacement (m)", a.peak_displacement, b.peak_displacement);
  it.add("state.peak_step", a.peak_step, b.peak_step);
  it.add("state.first_break_step", a.first_break_step, b.first_break_step);
  it.add("state.first_break_force (N/m)", a.first_break_force, b.first_break_force);
  it.add("state.first_break_displacement (m)", a.first_break_displacement, b.first_break_displacement);
  it.add("state.largest_fragment", a.largest_fragment, b.largest_fragment);
}

void spec_items(Items& it, const CrushSpec& a, const CrushSpec& b) {
  it.add("diameter (m)", a.diameter, b.diameter);
  it.add("size_index", a.size_index, b.size_index);
  it.add("grain_index", a.grain_index, b.grain_index);
  const CrushSettings &x = a.settings, &y = b.settings;
  it.add("crush.platen_speed_m_s", x.platen_speed, y.platen_speed);
  it.add("crush.speed_fraction", x.speed_fraction, y.speed_fraction);
  it.add("crush.platen_friction", x.platen_friction, y.platen_friction);
  it.add("crush.force_drop", x.force_drop, y.force_drop);
  it.add("crush.split_fraction", x.split_fraction, y.split_fraction);
  it.add("crush.max_displacement", x.max_displacement, y.max_displacement);
  it.add("crush.dt_fraction", x.dt_fraction, y.dt_fraction);
  it.add("crush.sample_every", x.sample_every, y.sample_every);
  it.add("crush.orientation random", x.random_orientation, y.random_orientation);
  // The series as a whole: its material, bonds, strengths, cells, seed, dt.
  const std::string sa = encode_protocol({a.base, BiaxialState{}, true});
  const std::string sb = encode_protocol({b.base, BiaxialState{}, true});
  if (sa != sb) it.v.push_back("series (the grain's material, bonds, strengths, cells, seed or dt)");
}

}  // namespace

std::string crush_difference(std::string_view a, std::string_view b) {
  CrushImage x, y;
  try {
    x = decode_crush(canonical_crush_blob(a));
    y = decode_crush(canonical_crush_blob(b));
  } catch (const FileError& e) {
    return std::string("a crush blob does not decode: ") + e.what();
  }
  if (encode_crush(x) == encode_crush(y)) return {};
  Items it;
  state_items(it, x.state, y.state);
  spec_items(it, x.spec, y.spec);
  if (it.v.empty()) return "the crush blobs differ in bits their fields print alike (a -0 or a NaN)";
  std::string out = "first differing field " + it.v[0];
  for (std::size_t k = 1; k < it.v.size() && k < 4; ++k) out += (k == 1 ? "; also " : ", ") + it.v[k];
  if (it.v.size() > 4) out += " and " + std::to_string(it.v.size() - 4) + " more";
  return out;
}

}  // namespace breccia
