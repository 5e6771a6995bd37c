// Splitting a convex base polygon into convex sub-polygons that tile it exactly
// (docs/model.md section 1), and the shared edges that become bonds. Deterministic
// for a given Rng state: only Rng draws and deterministic arithmetic are used.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "geom/rng.hpp"
#include "geom/vec2.hpp"

namespace breccia {

/// A piece is accepted only if it passes validate_polygon, has at least
/// split_min_area_fraction(k) of the base area, no edge shorter than kSplitMinEdge
/// times the base's equivalent diameter, and a roundness 4 pi A / P^2 of at
/// least kSplitMinRoundness (a 1:5 rectangle has 0.44, a 1:10 one 0.26: the
/// limit keeps slivers out, which repeated chords would otherwise make);
/// otherwise the split is redrawn.
inline constexpr double kSplitMinAreaFraction = 0.05;
inline constexpr double kSplitMinEdge = 1e-3;
inline constexpr double kSplitMinRoundness = 0.3;
/// The most pieces a split makes (a larger k is treated as this).
inline constexpr int kSplitMaxPieces = 64;
/// Up to this many pieces the floors are fractions of the grain (5 % of its
/// area); above it they follow the mean piece, so that k pieces fit: 5 % of
/// the area is unreachable for more than about 14 pieces, whose mean is 7 %.
inline constexpr int kSplitGrainScaledPieces = 10;

/// The smallest piece of a split into k, as a fraction of the base area:
/// 5 % up to 10 pieces, then half the mean piece, 0.5 / k.
inline constexpr double split_min_area_fraction(int k) {
  return k <= kSplitGrainScaledPieces ? kSplitMinAreaFraction
                                      : kSplitMinAreaFraction * kSplitGrainScaledPieces / k;
}

/// Voronoi split: k seeds drawn inside the base (at least 0.5 sqrt(A/k) apart
/// and 0.15 sqrt(A/k) from its edges, so that cells are not slivers); cell i
/// is the base clipped by the perpendicular bisectors of seed i with every
/// other seed. Pieces are counter-clockwise and valid; if k pieces cannot be
/// made (after 64 draws for each count) fewer are returned, at least {base};
/// k above kSplitMaxPieces (64) is treated as 64.
/// Throws std::invalid_argument if the base itself is not a valid polygon.
std::vector<std::vector<Vec2>> split_voronoi(std::span<const Vec2> base, int k, Rng& rng);

/// Chord split: repeatedly cut the largest piece by a straight chord through
/// a random point near its centroid (within 0.15 sqrt(area) per axis) at a
/// random angle, until k pieces. Same guarantees as split_voronoi.
std::vector<std::vector<Vec2>> split_chords(std::span<const Vec2> base, int k, Rng& rng);

/// Checks that parts tile base: each part valid, areas summing to the base
/// area (relative 1e-9), no two parts overlapping (area below 1e-9 of the
/// base's), every vertex inside the base (within 1e-9 of its size). Returns
/// "" when they do, else a message naming the first failure.
std::string check_tiling(std::span<const Vec2> base, const std::vector<std::vector<Vec2>>& parts);

/// The common boundary of parts a < b: the segment p0 -> p1 (along a's edge,
/// counter-clockwise for a).
struct SharedEdge {
  int a = 0, b = 0;
  Vec2 p0, p1;
};

/// For every pair of parts whose boundaries share a segment longer than
/// min_length (m): two edges, one of each, collinear (within 1e-9 of the
/// parts' extent) with opposite directions, overlapping along their length.
/// One entry per pair, a < b, sorted by (a, b).
std::vector<SharedEdge> shared_edges(const std::vector<std::vector<Vec2>>& parts, double min_length);

}  // namespace breccia
