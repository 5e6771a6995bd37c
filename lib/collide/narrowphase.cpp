#include "collide/narrowphase.hpp"

#include <algorithm>

namespace breccia {

void NarrowOutput::resize(std::size_t n) {
  hit.assign(n, 0);
  for (auto* v : {&area, &px, &py, &nx, &ny, &depth}) v->resize(n);
}

bool pair_geometry(const Bodies& b, std::int32_t i, std::int32_t j, ContactGeom& g) {
  const double dx = b.x[j] - b.x[i], dy = b.y[j] - b.y[i], r = b.radius[i] + b.radius[j];
  if (dx * dx + dy * dy >= r * r) return false;
  Overlap o;
  if (!overlap_convex(&b.world[b.vbegin[i]], b.vcount[i], &b.world[b.vbegin[j]], b.vcount[j], o))
    return false;
  const double lmin = kChordMinFraction * std::min(b.radius[i], b.radius[j]);
  g = contact_from_overlap(o, {b.x[i], b.y[i]}, {b.x[j], b.y[j]}, lmin);
  return true;
}

SimdLevel resolve_simd(SimdLevel requested) {
  // The SIMD kernels arrive with the performance work; until then every level
  // runs the scalar reference, which is what they must match bit for bit.
  (void)requested;
  return SimdLevel::scalar;
}

const char* simd_name(SimdLevel s) {
  switch (s) {
    case SimdLevel::automatic: return "auto";
    case SimdLevel::scalar: return "scalar";
    case SimdLevel::avx2: return "avx2";
    case SimdLevel::avx512: return "avx512";
  }
  return "?";
}

void narrow_phase(const Bodies& b, const std::vector<std::uint64_t>& pairs,
                  const std::vector<std::uint64_t>& bonded, ContactLaw law, SimdLevel simd, int threads,
                  NarrowOutput& out) {
  (void)simd;
  const auto n = static_cast<std::int64_t>(pairs.size());
  out.resize(pairs.size());
  const bool energy = law == ContactLaw::energy_conserving;
#pragma omp parallel for schedule(static) num_threads(threads) if (n > 512)
  for (std::int64_t k = 0; k < n; ++k) {
    const std::uint64_t key = pairs[k];
    if (!bonded.empty() && std::binary_search(bonded.begin(), bonded.end(), key)) continue;
    const auto i = static_cast<std::int32_t>(key >> 32), j = static_cast<std::int32_t>(key & 0xffffffffu);
    ContactGeom g;
    if (!pair_geometry(b, i, j, g)) continue;
    out.hit[k] = 1;
    out.area[k] = g.area;
    out.nx[k] = energy ? g.chord_normal.x : g.normal.x;
    out.ny[k] = energy ? g.chord_normal.y : g.normal.y;
    out.px[k] = energy ? g.mid.x : g.point.x;
    out.py[k] = energy ? g.mid.y : g.point.y;
    out.depth[k] = energy ? g.chord : g.depth;
  }
}

}  // namespace breccia
