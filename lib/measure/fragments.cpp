#include "measure/fragments.hpp"

#include <stdexcept>
#include <utility>

#include "geom/polygon.hpp"

namespace breccia {

namespace {
// Iterative find with path halving: no recursion depth problem on long chains.
int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

void check_index(int i, int n, const char* what) {
  if (i < 0 || i >= n) throw std::invalid_argument(what);
}
}  // namespace

Fragments find_fragments(int n, std::span<const std::pair<int, int>> intact_bonds) {
  if (n < 0) throw std::invalid_argument("find_fragments: n < 0");
  std::vector<int> parent(n), size(n, 1);
  for (int i = 0; i < n; ++i) parent[i] = i;
  for (auto [a, b] : intact_bonds) {
    check_index(a, n, "find_fragments: bond names a sub-particle outside 0..n-1");
    check_index(b, n, "find_fragments: bond names a sub-particle outside 0..n-1");
    int ra = find_root(parent, a), rb = find_root(parent, b);
    if (ra == rb) continue;
    if (size[ra] < size[rb]) std::swap(ra, rb);
    parent[rb] = ra;
    size[ra] += size[rb];
  }
  // Scanning members in increasing order meets each fragment first at its
  // smallest member: labels ordered by smallest member, whatever the roots.
  Fragments fr;
  fr.label.assign(n, -1);
  std::vector<int> root_label(n, -1);
  for (int i = 0; i < n; ++i) {
    const int r = find_root(parent, i);
    if (root_label[r] < 0) root_label[r] = fr.count++;
    fr.label[i] = root_label[r];
  }
  return fr;
}

std::vector<double> fragment_areas(const Fragments& fr, std::span<const double> sub_area) {
  if (sub_area.size() != fr.label.size())
    throw std::invalid_argument("fragment_areas: one area per sub-particle expected");
  std::vector<double> area(fr.count, 0.0);
  for (std::size_t i = 0; i < sub_area.size(); ++i) area[fr.label[i]] += sub_area[i];
  return area;
}

std::vector<double> fragment_equivalent_diameters(const Fragments& fr, std::span<const double> sub_area) {
  std::vector<double> d = fragment_areas(fr, sub_area);
  for (double& v : d) v = equivalent_diameter(v);
  return d;
}

std::vector<int> fragment_sizes(const Fragments& fr) {
  std::vector<int> s(fr.count, 0);
  for (int l : fr.label) ++s[l];
  return s;
}

std::vector<std::pair<int, int>> fragment_contacts(const Fragments& fr,
                                                   std::span<const std::pair<int, int>> sub_contacts) {
  const int n = static_cast<int>(fr.label.size());
  std::vector<std::pair<int, int>> out;
  out.reserve(sub_contacts.size());
  for (auto [a, b] : sub_contacts) {
    check_index(a, n, "fragment_contacts: contact names a sub-particle outside 0..n-1");
    check_index(b, n, "fragment_contacts: contact names a sub-particle outside 0..n-1");
    const int la = fr.label[a], lb = fr.label[b];
    if (la != lb) out.emplace_back(la, lb);
  }
  return out;
}

}  // namespace breccia
