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

bool update_broadphase(BroadPhase& bp, const Bodies& b, double skin, int threads) {
  bool need = !bp.valid || bp.ref_x.size() != b.size() || bp.skin != skin;
  if (!need) {
    // Rebuild when any body moved more than half the skin: two bodies closing
    // on each other then still cannot have skipped the skin between them.
    const double lim2 = 0.25 * skin * skin;
    const auto n = static_cast<std::int64_t>(b.size());
    need = parallel_any(n, threads, kParallelBroad, [&](std::int64_t i) {
      const double dx = b.x[i] - bp.ref_x[i], dy = b.y[i] - bp.ref_y[i];
      return dx * dx + dy * dy > lim2;
    });
  }
  if (need) rebuild_broadphase(bp, b, skin, threads);
  return need;
}

}  // namespace breccia
