// Average coordination number Z = 2 Nc / Np, with and without rattlers
// (docs/model.md section 6; paper Fig. 6).
#pragma once
#include <span>
#include <utility>

namespace breccia {

/// Nodes are fragments (or bodies) 0..n_nodes-1; contacts are the
/// force-carrying unbonded contacts already mapped to node pairs (see
/// fragment_contacts in measure/fragments.hpp). Each listed contact counts
/// once: two fragments touching at two points (sub-particle contacts) are two
/// contacts, as each carries its own force; set distinct_pairs to count a node
/// pair once instead. Pairs (i, i) are ignored (internal to a node).
struct CoordInput {
  int n_nodes = 0;
  std::span<const std::pair<int, int>> contacts;
};

struct Coordination {
  double z = 0.0;              ///< 2 Nc / Np over all nodes (0 if Np = 0)
  double z_no_rattlers = 0.0;  ///< 2 Nc' / Np' over the nodes left (0 if none)
  int contacts = 0;            ///< Nc
  int nodes = 0;               ///< Np
  int rattlers = 0;            ///< Np - Np'
};

/// Rattlers: nodes with fewer than min_contacts contacts are removed, which
/// lowers their neighbours' counts, until none is left to remove. The nodes
/// left are the min_contacts-core of the contact graph, which is unique, so the
/// result does not depend on removal order. min_contacts = 2 is the common 2D
/// criterion (a body needs at least two contacts to carry load); some authors
/// use d + 1 = 3. Throws std::invalid_argument on an index outside 0..n_nodes-1.
Coordination coordination(const CoordInput& in, int min_contacts = 2, bool distinct_pairs = false);

}  // namespace breccia
