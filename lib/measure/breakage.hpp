// Breakage counts (docs/model.md section 6; paper Fig. 5): bonds broken, by mode,
// and base particles with at least one broken bond.
#pragma once
#include <span>

namespace breccia {

/// Mode of failure of a bond (0 when intact or unknown).
enum BondMode : int { kBondIntact = 0, kBondTension = 1, kBondCompression = 2, kBondShear = 3 };

/// One bond: the base particle it belongs to (0..n_base-1), its failure mode
/// and whether it is broken.
struct BondStatus {
  int base = 0;
  int mode = kBondIntact;
  bool broken = false;
};

struct BreakageSummary {
  int bonds = 0;         ///< bonds in total
  int broken = 0;        ///< broken bonds, any mode
  int tension = 0, compression = 0, shear = 0;
  int unknown_mode = 0;  ///< broken with mode 0 or outside 1..3
  int bases = 0;         ///< base particles in total (n_base)
  int bases_broken = 0;  ///< base particles with >= 1 broken bond

  /// 100 * count / bonds (0 when there are no bonds), e.g. percent_of_bonds(broken).
  double percent_of_bonds(int count) const { return bonds > 0 ? 100.0 * count / bonds : 0.0; }
  /// 100 * count / broken: share of the breaks, e.g. percent_of_breaks(shear).
  double percent_of_breaks(int count) const { return broken > 0 ? 100.0 * count / broken : 0.0; }
  double percent_broken() const { return percent_of_bonds(broken); }
  /// 100 * bases_broken / bases (0 when there are no bases).
  double percent_bases_broken() const { return bases > 0 ? 100.0 * bases_broken / bases : 0.0; }
};

/// Counts over the bonds; n_base is passed because a base particle of one
/// sub-particle has no bonds and would be missing from the span. A base id
/// outside 0..n_base-1 throws std::invalid_argument.
BreakageSummary summarise_breakage(std::span<const BondStatus> bonds, int n_base);

}  // namespace breccia
