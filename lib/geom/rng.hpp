// Counter-based random numbers: output k of stream (seed) is a pure function of
// (seed, k), so a run restarted from a checkpoint draws the same numbers, and
// no std:: distribution (whose output differs between standard libraries) is used.
#pragma once
#include <cstdint>

namespace breccia {

/// SplitMix64 finaliser: a bijective 64-bit mix with good avalanche.
inline constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

struct Rng {
  std::uint64_t seed = 0;
  std::uint64_t counter = 0;

  std::uint64_t next_u64() { return mix64(mix64(seed) ^ (counter++ * 0xD1B54A32D192ED03ull)); }
  /// Uniform in [0, 1) with 53 random bits: exact in binary, the same everywhere.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n), n > 0 (modulo bias below 2^-40 for n < 2^24).
  std::uint32_t below(std::uint32_t n) { return static_cast<std::uint32_t>(next_u64() % n); }
};

}  // namespace breccia
