#include "geom/split.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "geom/clip.hpp"
#include "geom/polygon.hpp"
#include "geom/trig.hpp"

namespace breccia {
namespace {

using Poly = std::vector<Vec2>;

constexpr int kAttempts = 64;         // redraws per piece count
constexpr int kMaxPieces = kSplitMaxPieces;  // larger k is treated as this
constexpr int kSeedTries = 200;       // dart throws per Voronoi seed
constexpr double kSeedSpacing = 0.5;  // of sqrt(A/k)
constexpr double kSeedMargin = 0.15;  // of sqrt(A/k)
constexpr double kChordOffset = 0.15; // of sqrt(piece area), per axis
// Clipping leaves exact or near duplicates (a line through a vertex gives it
// twice) and near-collinear vertices; these limits, relative to the base
// size, are far below kSplitMinEdge and change areas by < 1e-11 relative.
constexpr double kMergeTol = 1e-11;
constexpr double kCollinearTol = 1e-11;

struct Base {
  double area = 0.0;
  double size = 0.0;  // equivalent diameter, m
};

Base base_info(std::span<const Vec2> base) {
  const std::string msg = validate_polygon(base);
  if (!msg.empty()) throw std::invalid_argument("split: base polygon is invalid: " + msg);
  Base b;
  b.area = signed_area(base);
  b.size = equivalent_diameter(b.area);
  return b;
}

// Removes near-duplicate and near-collinear vertices until none is left.
Poly clean(Poly v, double size) {
  bool changed = true;
  while (changed && v.size() >= 3) {
    changed = false;
    const std::size_t n = v.size();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 a = v[(k + n - 1) % n], b = v[k], c = v[(k + 1) % n];
      const double ac = length(c - a);
      // Distance of b from the line a-c (or from a when a and c coincide).
      const double dev = ac > 0.0 ? std::fabs(cross(c - a, b - a)) / ac : length(b - a);
      if (length(b - a) <= kMergeTol * size || dev <= kCollinearTol * size) {
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(k));
        changed = true;
        break;
      }
    }
  }
  return v;
}

// pieces: how many the split is making (it sets the area floor).
bool acceptable(const Poly& p, const Base& b, int pieces) {
  if (!validate_polygon(p).empty()) return false;
  if (signed_area(p) < split_min_area_fraction(pieces) * b.area) return false;
  double perimeter = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double l = length(p[(k + 1) % p.size()] - p[k]);
    if (l < kSplitMinEdge * b.size) return false;
    perimeter += l;
  }
  return 4.0 * trig_detail::kPiHi * signed_area(p) >= kSplitMinRoundness * perimeter * perimeter;
}

// Keeps the part of v with dot(p, n) <= offset.
Poly clip(const Poly& v, Vec2 n, double offset) {
  // Oversized input is returned empty (the caller redraws).
  // clip_halfplane writes at most twice its input (every edge crossing).
  if (v.size() > static_cast<std::size_t>(kMaxOverlapVertices)) return {};
  Vec2 out[2 * kMaxOverlapVertices];
  const int m = clip_halfplane(v.data(), static_cast<int>(v.size()), n, offset, out);
  return Poly(out, out + m);
}

double signed_dist_inside(std::span<const Vec2> poly, Vec2 p) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vec2 e0 = poly[k], e = poly[(k + 1) % poly.size()] - e0;
    d = std::fmin(d, cross(e, p - e0) / length(e));
  }
  return d;
}

bool draw_seeds(std::span<const Vec2> base, int k, double area, Rng& rng, std::vector<Vec2>& seeds) {
  Vec2 lo = base[0], hi = base[0];
  for (const Vec2 p : base) {
    lo = {std::fmin(lo.x, p.x), std::fmin(lo.y, p.y)};
    hi = {std::fmax(hi.x, p.x), std::fmax(hi.y, p.y)};
  }
  const double cell = std::sqrt(area / k);
  seeds.clear();
  for (int i = 0; i < k; ++i) {
    bool placed = false;
    for (int t = 0; t < kSeedTries && !placed; ++t) {
      const double x = rng.uniform(lo.x, hi.x);
      const double y = rng.uniform(lo.y, hi.y);
      const Vec2 p{x, y};
      if (signed_dist_inside(base, p) < kSeedMargin * cell) continue;
      bool far = true;
      for (const Vec2 s : seeds)
        if (length(p - s) < kSeedSpacing * cell) far = false;
      if (far) {
        seeds.push_back(p);
        placed = true;
      }
    }
    if (!placed) return false;
  }
  return true;
}

}  // namespace

std::vector<Poly> split_voronoi(std::span<const Vec2> base, int k, Rng& rng) {
  const Base b = base_info(base);
  std::vector<Vec2> seeds;
  for (int kk = std::min(k, kMaxPieces); kk >= 2; --kk) {
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      if (!draw_seeds(base, kk, b.area, rng, seeds)) continue;
      std::vector<Poly> cells;
      bool ok = true;
      for (int i = 0; i < kk && ok; ++i) {
        Poly cell(base.begin(), base.end());
        for (int j = 0; j < kk && !cell.empty(); ++j) {
          if (j == i) continue;
          // One bisector per pair, computed from (min, max) and negated for
          // the other cell, so both cells classify every point alike.
          const int lo = std::min(i, j), hi = std::max(i, j);
          const Vec2 d = seeds[static_cast<std::size_t>(hi)] - seeds[static_cast<std::size_t>(lo)];
          const Vec2 n = (1.0 / length(d)) * d;
          const double off = dot(n, 0.5 * (seeds[static_cast<std::size_t>(lo)] + seeds[static_cast<std::size_t>(hi)]));
          cell = i == lo ? clip(cell, n, off) : clip(cell, -n, -off);
        }
        cell = clean(std::move(cell), b.size);
        ok = acceptable(cell, b, kk);
        if (ok) cells.push_back(std::move(cell));
      }
      if (ok) return cells;
    }
  }
  return {Poly(base.begin(), base.end())};
}

std::vector<Poly> split_chords(std::span<const Vec2> base, int k, Rng& rng) {
  const Base b = base_info(base);
  std::vector<Poly> pieces{Poly(base.begin(), base.end())};
  std::vector<double> areas{b.area};
  const double pi = trig_detail::kPiHi;
  const int target = std::min(k, kMaxPieces);
  while (static_cast<int>(pieces.size()) < target) {
    // The largest piece, lowest index on ties.
    const std::size_t i = static_cast<std::size_t>(std::max_element(areas.begin(), areas.end()) - areas.begin());
    const Poly& p = pieces[i];
    const MassProps mp = mass_properties(p);
    const double r = kChordOffset * std::sqrt(mp.area);
    bool cut = false;
    for (int attempt = 0; attempt < kAttempts && !cut; ++attempt) {
      const Vec2 q = mp.centroid + Vec2{rng.uniform(-r, r), rng.uniform(-r, r)};
      const double theta = rng.uniform(0.0, pi);
      const Vec2 n{det_cos(theta), det_sin(theta)};
      const double off = dot(n, q);
      // The two halves use exactly negated tests, so they share the cut's
      // end points bit for bit.
      Poly left = clean(clip(p, n, off), b.size);
      Poly right = clean(clip(p, -n, -off), b.size);
      if (!acceptable(left, b, target) || !acceptable(right, b, target)) continue;
      areas[i] = signed_area(left);
      areas.push_back(signed_area(right));
      pieces[i] = std::move(left);
      pieces.push_back(std::move(right));
      cut = true;
    }
    if (!cut) break;  // fewer pieces rather than invalid ones
  }
  return pieces;
}

std::string check_tiling(std::span<const Vec2> base, const std::vector<Poly>& parts) {
  const std::string bmsg = validate_polygon(base);
  if (!bmsg.empty()) return "base: " + bmsg;
  if (parts.empty()) return "no parts";
  const double base_area = signed_area(base);
  const double size = equivalent_diameter(base_area);
  double sum = 0.0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string msg = validate_polygon(parts[i]);
    if (!msg.empty()) return "part " + std::to_string(i) + ": " + msg;
    sum += signed_area(parts[i]);
    for (std::size_t k = 0; k < parts[i].size(); ++k)
      if (signed_dist_inside(base, parts[i][k]) < -1e-9 * size)
        return "part " + std::to_string(i) + " vertex " + std::to_string(k) + " lies outside the base";
  }
  if (std::fabs(sum - base_area) > 1e-9 * base_area)
    return "part areas sum to " + std::to_string(sum) + " m^2, base area " + std::to_string(base_area) + " m^2";
  for (std::size_t i = 0; i < parts.size(); ++i)
    for (std::size_t j = i + 1; j < parts.size(); ++j) {
      Overlap o;
      if (overlap_convex(parts[i].data(), static_cast<int>(parts[i].size()), parts[j].data(),
                         static_cast<int>(parts[j].size()), o) &&
          o.area > 1e-9 * base_area)
        return "parts " + std::to_string(i) + " and " + std::to_string(j) + " overlap by " +
               std::to_string(o.area) + " m^2";
    }
  return {};
}

std::vector<SharedEdge> shared_edges(const std::vector<Poly>& parts, double min_length) {
  std::vector<SharedEdge> out;
  if (parts.empty()) return out;
  Vec2 lo = parts[0][0], hi = parts[0][0];
  for (const Poly& p : parts)
    for (const Vec2 v : p) {
      lo = {std::fmin(lo.x, v.x), std::fmin(lo.y, v.y)};
      hi = {std::fmax(hi.x, v.x), std::fmax(hi.y, v.y)};
    }
  const double tol = 1e-9 * length(hi - lo);
  for (std::size_t a = 0; a < parts.size(); ++a)
    for (std::size_t b = a + 1; b < parts.size(); ++b) {
      const Poly &pa = parts[a], &pb = parts[b];
      double best = 0.0;
      SharedEdge e{static_cast<int>(a), static_cast<int>(b), {}, {}};
      for (std::size_t i = 0; i < pa.size(); ++i) {
        const Vec2 a0 = pa[i], a1 = pa[(i + 1) % pa.size()];
        const double la = length(a1 - a0);
        const Vec2 ua = (1.0 / la) * (a1 - a0);
        for (std::size_t j = 0; j < pb.size(); ++j) {
          const Vec2 b0 = pb[j], b1 = pb[(j + 1) % pb.size()];
          if (!(dot(a1 - a0, b1 - b0) < 0.0)) continue;
          const Vec2 ub = (1.0 / length(b1 - b0)) * (b1 - b0);
          // Each edge's end points lie on the other's line.
          if (std::fabs(cross(ua, b0 - a0)) > tol || std::fabs(cross(ua, b1 - a0)) > tol) continue;
          if (std::fabs(cross(ub, a0 - b0)) > tol || std::fabs(cross(ub, a1 - b0)) > tol) continue;
          const double s0 = dot(ua, b0 - a0), s1 = dot(ua, b1 - a0);
          const double t0 = std::fmax(0.0, std::fmin(s0, s1)), t1 = std::fmin(la, std::fmax(s0, s1));
          if (t1 - t0 > best) {
            best = t1 - t0;
            e.p0 = a0 + t0 * ua;
            e.p1 = a0 + t1 * ua;
          }
        }
      }
      if (best > min_length && best > tol) out.push_back(e);
    }
  return out;
}

}  // namespace breccia
