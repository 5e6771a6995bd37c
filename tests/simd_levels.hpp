// The SIMD levels a test runs at: scalar, then each wider one this CPU has.
// A missing one is a visible doctest warning, not a silent pass; the test
// programs also carry one test case per wide level, skipped (and counted as
// skipped in doctest's summary) where the CPU lacks it.
#pragma once
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "collide/narrowphase.hpp"

namespace breccia::test {

inline bool cpu_has(SimdLevel l) { return resolve_simd(l) == l; }

inline std::vector<SimdLevel> simd_levels() {
  std::vector<SimdLevel> out{SimdLevel::scalar};
  for (const SimdLevel l : {SimdLevel::avx2, SimdLevel::avx512}) {
    if (cpu_has(l))
      out.push_back(l);
    else
      WARN_MESSAGE(cpu_has(l), "this CPU lacks " << std::string(simd_name(l)) << ": not tested");
  }
  return out;
}

}  // namespace breccia::test
