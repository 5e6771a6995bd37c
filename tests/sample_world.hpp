// A small deterministic world that exercises every part of the state that a
// checkpoint must carry: polygons falling under gravity in a box of walls
// (contacts with shear history, wall contacts), and two base particles of two
// bonded halves each: a weak bond that breaks on impact (break events) and a
// strong one that stays intact. Used by the
// checkpoint/record tests, the fuzz seed corpus and the docs' examples.
#pragma once
#include <cstdint>

#include "step/world.hpp"

namespace breccia {

struct SampleWorldSpec {
  int polygons = 30;                 ///< random convex polygons, in rows of 6
  std::uint64_t seed = 1;            ///< their shapes and jitter
  bool bonded_pair = true;           ///< add the weak two-part base particle
  bool strong_pair = true;           ///< and a strong one, whose bond stays intact
  double bond_sigma_t = 2.0e3;       ///< its tensile strength, Pa (weak: it breaks on landing)
  double dt = 2.0e-4;                ///< s
};

World make_sample_world(const SampleWorldSpec& spec = {});

}  // namespace breccia
