// Narrow phase: exact overlap geometry for every candidate pair (docs/model.md
// section 2). One output slot per candidate, so the work splits across threads
// and SIMD lanes without changing any bit.
#pragma once
#include <cstdint>
#include <vector>

#include "collide/contact_geometry.hpp"
#include "state/bodies.hpp"

namespace breccia {

enum class SimdLevel : std::uint8_t { automatic = 0, scalar = 1, avx2 = 2, avx512 = 3 };
enum class ContactLaw : std::uint8_t { area_depth = 0, energy_conserving = 1 };

struct NarrowOutput {
  std::vector<std::uint8_t> hit;  ///< 1 when the pair overlaps with area > 0
  std::vector<double> area, px, py, nx, ny, depth;
  void resize(std::size_t n);
};

/// What the narrow phase keeps from one step to the next: each pair's
/// classification (which edges of B may cut A, or separated) and how far the
/// two bodies may move before it could change. A pair whose bodies moved less
/// than that since it was classified reuses the answer instead of being
/// classified again. This changes no bit: the classification only decides
/// which clips are skipped, skipping is exact for an edge that keeps every
/// vertex of A, and clipping by more edges than needed is the reference
/// itself (docs/performance-history.md, "Between steps").
///
/// The bound: with p = conj(q_B) (a - x_B) a vertex of A in B's frame,
/// |dp| <= |dx_A| + |dq_A| r_A + |dx_B| + |dq_B| (2 r_A + r_B) between two
/// configurations in which the bounding circles overlap (|x_A - x_B| <
/// r_A + r_B). Each body's displacement is measured from one reference
/// configuration, so a pair classified at t0 with clearance c stays valid at
/// t while D(t) < c - D(t0) (triangle inequality), where D is the bound
/// above from the reference. Clearances are capped at r_min / 4, which keeps
/// the coordinate scale S of the classification within 1.5x (its rounding
/// allowance, narrow_kernel_impl.hpp).
struct NarrowCache {
  std::vector<double> rx, ry, rqc, rqs;  ///< reference configuration per body
  std::vector<std::uint32_t> cap;        ///< per pair of the list (kSeparated or the edges that may cut)
  std::vector<double> margin;            ///< per pair: clearance beyond the reference, m (NaN: classify)
  /// The candidate keys cap and margin are for: when the list changes (a
  /// broad-phase rebuild, a bond broken), the pairs in both lists keep their
  /// entries, which hold as long as the reference does.
  std::vector<std::uint64_t> keys;
  std::uint64_t list_version = ~std::uint64_t{0};
  std::int64_t classified = 0, reused = 0;  ///< pairs of the last call
  std::int64_t classified_total = 0, reused_total = 0;  ///< since the cache was made (for tests and benchmarks)
  bool renew = false;                       ///< take a new reference at the next call
  /// The candidates scanned (indices into the list, ascending): the others
  /// are dormant, provably dropped by the scan while the largest pair bound
  /// D stays at or under `active_limit` (m): those whose classification says
  /// separated with a clearance above the limit, and those whose bounding
  /// circles were further apart, at the list's build, than the limit plus
  /// the D of then. A limit < 0: no list yet (built at the next call).
  std::vector<std::uint32_t> active;
  double active_limit = -1.0;
  std::int64_t dormant_reused = 0;  ///< dormant pairs whose circles overlapped at the build (counted as reused)
  std::int64_t active_builds = 0;   ///< lists built since the cache was made (for the benchmarks)
  int calls_since_build = 0;        ///< calls that used the list since it was built
  int full_scans_left = 0;          ///< calls to scan every candidate before trying a list again
};

/// Geometry of candidate pairs `pairs` (sorted keys, none of them bonded),
/// reusing classifications through `cache` (nullptr: classify every pair).
/// `list_version` must change whenever `pairs` does.
void narrow_phase(const Bodies& b, const std::vector<std::uint64_t>& pairs, ContactLaw law, SimdLevel simd,
                  int threads, NarrowOutput& out, NarrowCache* cache, std::uint64_t list_version);

/// Geometry of candidate pairs `pairs` (sorted keys); pairs present in the
/// sorted list `bonded` are skipped (an intact bond excludes contact).
/// For ContactLaw::energy_conserving, depth holds the chord length L and (px,
/// py) the chord midpoint, so that kn * depth is the force k_a L.
void narrow_phase(const Bodies& b, const std::vector<std::uint64_t>& pairs,
                  const std::vector<std::uint64_t>& bonded, ContactLaw law, SimdLevel simd, int threads,
                  NarrowOutput& out);

/// Geometry of one pair (the scalar reference): false when they do not overlap.
bool pair_geometry(const Bodies& b, std::int32_t i, std::int32_t j, ContactGeom& g);

/// The SIMD level narrow_phase uses for `requested` on this CPU.
SimdLevel resolve_simd(SimdLevel requested);
const char* simd_name(SimdLevel s);

}  // namespace breccia
