#include "collide/broadphase.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>

#include "state/contacts.hpp"
#include "state/parallel.hpp"

namespace breccia {

void rebuild_broadphase(BroadPhase& bp, const Bodies& b, double skin, int threads) {
  const auto n = static_cast<std::int64_t>(b.size());
  bp.pairs.clear();
  bp.ref_x = b.x;
  bp.ref_y = b.y;
  bp.skin = skin;
  bp.max_disp = 0.0;
  bp.valid = true;
  ++bp.rebuilds;
  if (n < 2) return;
  double rmax = 0.0, x0 = b.x[0], x1 = b.x[0], y0 = b.y[0], y1 = b.y[0];
  for (std::int64_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, b.radius[i]);
    x0 = std::min(x0, b.x[i]);
    x1 = std::max(x1, b.x[i]);
    y0 = std::min(y0, b.y[i]);
    y1 = std::max(y1, b.y[i]);
  }
  // A cell as wide as the largest interaction distance: neighbours are in the
  // 3x3 block. Cap the grid at ~4 cells a body so a far-flung body cannot
  // make it huge.
  double h = 2.0 * rmax + skin;
  const double span = std::max(x1 - x0, y1 - y0);
  while ((span / h + 1.0) * (span / h + 1.0) > 4.0 * static_cast<double>(n) + 16.0) h *= 2.0;
  const auto nx = static_cast<std::int64_t>((x1 - x0) / h) + 1;
  const auto ny = static_cast<std::int64_t>((y1 - y0) / h) + 1;
  std::vector<std::int64_t> cell(n), start(nx * ny + 1, 0), order(n);
  for (std::int64_t i = 0; i < n; ++i) {
    const auto cx = static_cast<std::int64_t>((b.x[i] - x0) / h);
    const auto cy = static_cast<std::int64_t>((b.y[i] - y0) / h);
    cell[i] = std::min(cx, nx - 1) + nx * std::min(cy, ny - 1);
    ++start[cell[i] + 1];
  }
  for (std::int64_t c = 0; c < nx * ny; ++c) start[c + 1] += start[c];
  {
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (std::int64_t i = 0; i < n; ++i) order[fill[cell[i]]++] = i;  // ascending ids per cell
  }
  // Each thread takes a contiguous range of bodies; concatenating the ranges in
  // order gives the same sorted list for any thread count.
  const int nt = std::max(1, threads);
  std::vector<std::vector<std::uint64_t>> part(nt);
  parallel_region(nt, n > kParallelBroad, [&](int t, int tn) {
    const std::int64_t lo = n * t / tn, hi = n * (t + 1) / tn;
    auto& out = part[t];
    std::vector<std::int32_t> mine;
    for (std::int64_t i = lo; i < hi; ++i) {
      mine.clear();
      const std::int64_t cx = cell[i] % nx, cy = cell[i] / nx;
      for (std::int64_t yy = std::max<std::int64_t>(0, cy - 1); yy <= std::min(ny - 1, cy + 1); ++yy)
        for (std::int64_t xx = std::max<std::int64_t>(0, cx - 1); xx <= std::min(nx - 1, cx + 1); ++xx) {
          const std::int64_t c = xx + nx * yy;
          for (std::int64_t k = start[c]; k < start[c + 1]; ++k) {
            const std::int64_t j = order[k];
            if (j <= i) continue;
            const double dx = b.x[j] - b.x[i], dy = b.y[j] - b.y[i];
            const double r = b.radius[i] + b.radius[j] + skin;
            if (dx * dx + dy * dy < r * r) mine.push_back(static_cast<std::int32_t>(j));
          }
        }
      std::sort(mine.begin(), mine.end());
      for (const auto j : mine) out.push_back(pair_key(static_cast<std::int32_t>(i), j));
    }
  });
  for (auto& p : part) bp.pairs.insert(bp.pairs.end(), p.begin(), p.end());
}

namespace {

// The two largest squared displacements since the rebuild (of any partition
// of the bodies: the same pair, so the decision does not depend on threads).
struct TopTwo {
  double a = 0.0, b = 0.0;  // a >= b
  void add(double v) {
    if (v > b) {
      if (v > a) {
        b = a;
        a = v;
      } else {
        b = v;
      }
    }
  }
};

}  // namespace

bool update_broadphase(BroadPhase& bp, const Bodies& b, double skin, int threads) {
  bool need = !bp.valid || bp.ref_x.size() != b.size() || bp.skin != skin;
  if (!need) {
    // Two bodies have closed on each other by at most the sum of their
    // displacements, so a pair left out (apart by more than the skin at the
    // rebuild) cannot overlap while the two largest displacements sum to less
    // than the skin. (The usual rule, a rebuild when any one body passes
    // half the skin, rebuilt 17 times where this rebuilds 12 over 4000 steps
    // of the settled pile, and twice as often on a 1e5-body lattice: the
    // largest displacement is often one body's alone.)
    const auto n = static_cast<std::int64_t>(b.size());
    const double *x = b.x.data(), *y = b.y.data(), *rx = bp.ref_x.data(), *ry = bp.ref_y.data();
    auto scan = [&](std::int64_t lo, std::int64_t hi) {
      TopTwo m;
      for (std::int64_t i = lo; i < hi; ++i) {
        const double dx = x[i] - rx[i], dy = y[i] - ry[i];
        m.add(dx * dx + dy * dy);
      }
      return m;
    };
    TopTwo all;
    if (threads > 1 && n > kParallelBroad) {
      std::vector<TopTwo> part(static_cast<std::size_t>(threads));
      parallel_region(threads, true, [&](int t, int tn) { part[t] = scan(n * t / tn, n * (t + 1) / tn); });
      for (const TopTwo& m : part) {
        all.add(m.a);
        all.add(m.b);
      }
    } else {
      all = scan(0, n);  // (no allocation on one thread: this runs every step)
    }
    // (1e-9: room for the rounding of the square roots and the sum)
    bp.max_disp = std::sqrt(all.a);
    need = bp.max_disp + std::sqrt(all.b) > skin * (1.0 - 1e-9);
  }
  if (need) rebuild_broadphase(bp, b, skin, threads);
  return need;
}

}  // namespace breccia
