// CSV export of a state: bodies, contacts, wall contacts, bonds and break
// events, one file each, units in the header row (x_m, fn_N, ...).
// Numbers are written in the shortest form that reads back to the same double.
#pragma once
#include <string>
#include <vector>

#include "step/world.hpp"

namespace breccia {

/// Writes DIR/bodies.csv, contacts.csv, wall_contacts.csv, bonds.csv and
/// breaks.csv (creating DIR); returns the paths written. Throws FileError.
std::vector<std::string> export_csv(const World& w, const std::string& dir);

const char* break_mode_name(BreakMode m);

/// breaks.csv, the one layout of break events (export and campaign tests alike;
/// docs/outputs.md): one row per event in the order they happened.
const char* breaks_csv_header();
void write_breaks_csv(const World& w, const std::string& path);

}  // namespace breccia
