// Parallel loops that cost nothing when they run on one thread. An OpenMP
// region whose if() clause is false still enters libgomp and ends with a
// futex wake (a system call, ~0.5-3 us): with ~10 regions a step that was
// 2-6 % of a 1500-body step on one thread. These helpers only open a region
// when it will have more than one thread.
#pragma once
#include <cstdint>

#include <omp.h>

namespace breccia {

// The sizes above which the step's loops run in parallel (below them a loop
// costs less than waking the threads). A test that claims to exercise the
// parallel paths asserts that its scene is above all of them.
inline constexpr std::int64_t kParallelItems = 1024;      ///< contacts, bonds, candidate pairs, bodies (forces, gather)
inline constexpr std::int64_t kParallelTransform = 2048;  ///< bodies, vertex transform
inline constexpr std::int64_t kParallelBroad = 4096;      ///< bodies, broad phase and the narrow phase's motion bound

/// f(i) for i in [0, n), statically split over `threads` threads when
/// threads > 1 and n > min_parallel, else in a plain loop. f(i) must touch
/// only item i's outputs (so the order cannot matter).
template <class F>
void parallel_for(std::int64_t n, int threads, std::int64_t min_parallel, F&& f) {
  if (threads > 1 && n > min_parallel) {
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t i = 0; i < n; ++i) f(i);
  } else {
    for (std::int64_t i = 0; i < n; ++i) f(i);
  }
}

/// As parallel_for, with f returning true when it flags its item; returns
/// whether any item was flagged.
template <class F>
bool parallel_any(std::int64_t n, int threads, std::int64_t min_parallel, F&& f) {
  int any = 0;
  if (threads > 1 && n > min_parallel) {
#pragma omp parallel for schedule(static) num_threads(threads) reduction(| : any)
    for (std::int64_t i = 0; i < n; ++i)
      if (f(i)) any = 1;
  } else {
    for (std::int64_t i = 0; i < n; ++i)
      if (f(i)) any = 1;
  }
  return any != 0;
}

/// region(t, tn) on each of tn threads (tn = threads when `parallel`, else a
/// single call region(0, 1) on the calling thread).
template <class F>
void parallel_region(int threads, bool parallel, F&& region) {
  if (parallel && threads > 1) {
#pragma omp parallel num_threads(threads)
    region(omp_get_thread_num(), omp_get_num_threads());
  } else {
    region(0, 1);
  }
}

}  // namespace breccia
