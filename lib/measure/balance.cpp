#include "measure/balance.hpp"

#include <cmath>

namespace breccia {

double unbalanced_ratio(const World& w) {
  const Bodies& b = w.bodies;
  double sf = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) sf += std::sqrt(b.fx[i] * b.fx[i] + b.fy[i] * b.fy[i]);
  double sc = 0.0;
  std::size_t nc = 0;
  for (std::size_t k = 0; k < w.contacts.size(); ++k)
    if (w.contacts.fn[k] > 0.0) {
      sc += w.contacts.fn[k];
      ++nc;
    }
  for (std::size_t k = 0; k < w.wall_contacts.size(); ++k) {
    sc += w.wall_contacts.fn[k];
    ++nc;
  }
  if (nc == 0 || b.size() == 0) return 1.0;
  return (sf / static_cast<double>(b.size())) / (sc / static_cast<double>(nc));
}

}  // namespace breccia
