// The batched narrow-phase kernel (docs/performance.md): overlap geometry and
// contact geometry of a list of candidate pairs, W pairs at a time in the lanes
// of a wide type (lib/collide/simd.hpp). One template (narrow_kernel_impl.hpp)
// is compiled three times: scalar (W = 1, the reference instantiation), AVX2
// (4 lanes) and AVX-512 (8 lanes); each lane does exactly the operations of
// overlap_convex + contact_from_overlap in the same order, so all three give
// the bits of pair_geometry.
//
// Plain pointers only: the AVX units see no std::vector member function (an
// inline function compiled for AVX-512 must never be shared with other units).
#pragma once
#include <cstddef>
#include <cstdint>

namespace breccia {

/// The body arrays the kernel reads (Bodies' vectors' data()).
struct KernelBodies {
  const double* x = nullptr;
  const double* y = nullptr;
  const double* radius = nullptr;
  const double* world = nullptr;  ///< world-frame vertices, x0 y0 x1 y1 ... (Bodies::world)
  const std::int32_t* vbegin = nullptr;
  const std::int32_t* vcount = nullptr;
};

/// Pairs to evaluate: bodies i[k] < j[k] whose bounding circles overlap; the
/// result of pair k goes to slot[k] of the outputs. cap[k] (the clip only):
/// the edges of B that may cut A, from narrow_classify_*.
struct KernelPairs {
  const std::int32_t* i = nullptr;
  const std::int32_t* j = nullptr;
  const std::int64_t* slot = nullptr;
  const std::uint32_t* cap = nullptr;
  std::size_t count = 0;
};

/// narrow_classify_* result: bit e set when edge e of B may cut A; kSeparated
/// when an edge of B has every vertex of A outside it.
inline constexpr std::uint32_t kSeparated = 0x80000000u;

/// Everything the scalar reference computes for a pair, for the kernel tests.
struct KernelFull {
  double *area, *cx, *cy, *chx, *chy, *moment, *p1x, *p1y, *p2x, *p2y;
  double *nx, *ny, *cnx, *cny, *depth, *chord, *midx, *midy;
  std::int32_t* crossings;
};

/// Outputs, indexed by slot. hit[slot] is set to 1 for an overlap and left
/// untouched otherwise. Pairs the fast path cannot follow (a clip edge that
/// cuts the working polygon more than once, possible only through rounding)
/// are appended to fallback (their index in KernelPairs; capacity >= count)
/// for the scalar reference.
struct KernelOut {
  std::uint8_t* hit = nullptr;
  double *area = nullptr, *px = nullptr, *py = nullptr, *nx = nullptr, *ny = nullptr, *depth = nullptr;
  bool energy = false;  ///< ContactLaw::energy_conserving: (chord normal, mid, L)
  std::int64_t* fallback = nullptr;
  std::size_t fallback_count = 0;
  KernelFull* full = nullptr;  ///< optional: every field
};

/// Work counters of one call (for the benchmarks and docs/performance.md).
struct KernelStats {
  std::int64_t batches = 0, clips = 0, clip_slots = 0, skipped_clips = 0, fallbacks = 0;
};

/// Classification of each pair by the edges of B, exact for the clip that
/// follows (docs/performance-history.md, "The SIMD narrow phase"): with S the largest coordinate
/// magnitude of the pair and T = (|e.x| + |e.y|) S 2^-30, an edge with every
/// dc(a_k) > T keeps every vertex of every working polygon (their rounding
/// errors are ~1e-15 S), so clipping by it changes nothing and is skipped; an
/// edge with every dc(a_k) < -T empties the polygon: no overlap. Pairs whose
/// classification is uncertain are clipped by the edge.
/// margin (optional, one per pair): a distance, m, that the vertices of A may
/// move relative to B's frame before the answer could change (its use, and
/// why it is safe: narrowphase.hpp, NarrowCache); may be negative or +inf.
void narrow_classify_scalar(const KernelBodies& b, const KernelPairs& p, std::uint32_t* cap,
                            double* margin = nullptr);
void narrow_classify_avx2(const KernelBodies& b, const KernelPairs& p, std::uint32_t* cap,
                          double* margin = nullptr);
void narrow_classify_avx512(const KernelBodies& b, const KernelPairs& p, std::uint32_t* cap,
                            double* margin = nullptr);

/// The clip, area, chord and contact geometry of classified pairs (p.cap set).
void narrow_kernel_scalar(const KernelBodies& b, const KernelPairs& p, KernelOut& out, KernelStats* st);
void narrow_kernel_avx2(const KernelBodies& b, const KernelPairs& p, KernelOut& out, KernelStats* st);
void narrow_kernel_avx512(const KernelBodies& b, const KernelPairs& p, KernelOut& out, KernelStats* st);

struct Bodies;
struct NarrowOutput;
enum class ContactLaw : std::uint8_t;
enum class SimdLevel : std::uint8_t;

/// The narrow phase of an explicit list of pairs (i[k] < j[k]; bounding
/// circles not yet tested) on one thread, result k in slot k of out (resized
/// to n), at resolve_simd(simd): the filter, the classification, the binning,
/// the kernel and the scalar fallback of narrow_phase. For the tests and the
/// benchmarks; full (arrays of n, optional) receives every field of the hits.
void narrow_pairs(const Bodies& b, const std::int32_t* i, const std::int32_t* j, std::size_t n, ContactLaw law,
                  SimdLevel simd, NarrowOutput& out, KernelFull* full = nullptr, KernelStats* stats = nullptr);

/// Whether this build has the AVX2 / AVX-512 units (the CPU is checked apart).
bool narrow_kernel_has_avx2();
bool narrow_kernel_has_avx512();

}  // namespace breccia
