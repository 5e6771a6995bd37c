#include "measure/coordination.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace breccia {

Coordination coordination(const CoordInput& in, int min_contacts, bool distinct_pairs) {
  if (in.n_nodes < 0) throw std::invalid_argument("coordination: n_nodes < 0");
  std::vector<std::pair<int, int>> edges;
  edges.reserve(in.contacts.size());
  for (auto [i, j] : in.contacts) {
    if (i < 0 || j < 0 || i >= in.n_nodes || j >= in.n_nodes)
      throw std::invalid_argument("coordination: contact names a node outside 0..n_nodes-1");
    if (i == j) continue;
    edges.emplace_back(std::min(i, j), std::max(i, j));
  }
  if (distinct_pairs) {
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  }

  Coordination r;
  r.nodes = in.n_nodes;
  r.contacts = static_cast<int>(edges.size());
  if (r.nodes > 0) r.z = 2.0 * r.contacts / r.nodes;

  // Adjacency in CSR form: one entry per contact end, so repeated pairs count.
  const int n = in.n_nodes;
  std::vector<int> start(n + 1, 0), degree(n, 0);
  for (auto [i, j] : edges) {
    ++start[i + 1];
    ++start[j + 1];
  }
  for (int k = 0; k < n; ++k) start[k + 1] += start[k];
  std::vector<int> adj(start[n]), fill(start.begin(), start.end() - 1);
  for (auto [i, j] : edges) {
    adj[fill[i]++] = j;
    adj[fill[j]++] = i;
  }
  for (int k = 0; k < n; ++k) degree[k] = start[k + 1] - start[k];

  std::vector<char> removed(n, 0);
  std::vector<int> queue;
  for (int k = 0; k < n; ++k)
    if (degree[k] < min_contacts) {
      removed[k] = 1;
      queue.push_back(k);
    }
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const int k = queue[q];
    for (int e = start[k]; e < start[k + 1]; ++e) {
      const int m = adj[e];
      if (removed[m]) continue;
      if (--degree[m] < min_contacts) {
        removed[m] = 1;
        queue.push_back(m);
      }
    }
  }
  r.rattlers = static_cast<int>(queue.size());
  int kept = 0;
  for (auto [i, j] : edges) kept += (!removed[i] && !removed[j]);
  const int left = n - r.rattlers;
  if (left > 0) r.z_no_rattlers = 2.0 * kept / left;
  return r;
}

}  // namespace breccia
