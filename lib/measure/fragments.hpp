// Fragments: the connected components of sub-particles joined by intact bonds
// (docs/model.md section 6, fragment size distribution).
#pragma once
#include <span>
#include <utility>
#include <vector>

namespace breccia {

struct Fragments {
  std::vector<int> label;  ///< label[i] = fragment of sub-particle i, 0..count-1
  int count = 0;
};

/// Union-find (path halving, union by size) over sub-particles 0..n-1 joined by
/// the intact bonds. Canonical labels: fragments are numbered in increasing
/// order of their smallest member, so labels depend only on the partition, not
/// on bond order or orientation. Pairs (i, i) are ignored; an index outside
/// 0..n-1 throws std::invalid_argument.
Fragments find_fragments(int n, std::span<const std::pair<int, int>> intact_bonds);

/// Sum of sub-particle areas per fragment (sub_area.size() must equal
/// fr.label.size(), else std::invalid_argument), m^2.
std::vector<double> fragment_areas(const Fragments& fr, std::span<const double> sub_area);

/// Diameter of the circle of the same area as each fragment, m.
std::vector<double> fragment_equivalent_diameters(const Fragments& fr, std::span<const double> sub_area);

/// Sub-particles per fragment.
std::vector<int> fragment_sizes(const Fragments& fr);

/// Sub-particle contact pairs mapped to fragment pairs (as many entries as
/// there are contacts between different fragments, in input order; contacts
/// inside one fragment dropped), ready for coordination().
std::vector<std::pair<int, int>> fragment_contacts(const Fragments& fr,
                                                   std::span<const std::pair<int, int>> sub_contacts);

}  // namespace breccia
