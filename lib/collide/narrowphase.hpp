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
