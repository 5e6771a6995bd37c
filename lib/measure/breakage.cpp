#include "measure/breakage.hpp"

#include <stdexcept>
#include <vector>

namespace breccia {

BreakageSummary summarise_breakage(std::span<const BondStatus> bonds, int n_base) {
  if (n_base < 0) throw std::invalid_argument("summarise_breakage: n_base < 0");
  BreakageSummary s;
  s.bases = n_base;
  s.bonds = static_cast<int>(bonds.size());
  std::vector<char> hit(n_base, 0);
  for (const BondStatus& b : bonds) {
    if (b.base < 0 || b.base >= n_base)
      throw std::invalid_argument("summarise_breakage: base outside 0..n_base-1");
    if (!b.broken) continue;
    ++s.broken;
    switch (b.mode) {
      case kBondTension: ++s.tension; break;
      case kBondCompression: ++s.compression; break;
      case kBondShear: ++s.shear; break;
      default: ++s.unknown_mode; break;
    }
    if (!hit[b.base]) {
      hit[b.base] = 1;
      ++s.bases_broken;
    }
  }
  return s;
}

}  // namespace breccia
