// What `breccia diff` says of two crushes' protocol blobs (format/crush_diff.hpp):
// nothing for the same crush (its name, threads and SIMD level apart), else
// the first field that differs, in the blob's order, and what follows it.
#include <doctest/doctest.h>

#include <string>

#include "format/crush_blob.hpp"
#include "format/crush_diff.hpp"
#include "format/protocol_blob.hpp"

using namespace breccia;

namespace {

CrushImage grain() {
  CrushImage c;
  c.spec.base = paper_spec('B', 1e6);
  c.spec.base.name = "B_d0.2m_g1";
  c.spec.diameter = 0.2;
  c.state.gap0 = 0.19;
  c.state.speed = 1e-3;
  c.state.steps = 1000;
  c.state.peak_force = 2.5e5;
  return c;
}

}  // namespace

TEST_CASE("two crush blobs: nothing when they are the same crush, else the first differing field named") {
  const CrushImage a = grain();
  CrushImage b = a;
  b.spec.base.name = "renamed";
  b.spec.base.step.threads = 4;
  CHECK(crush_difference(encode_crush(a), encode_crush(b)).empty());
  CHECK(protocol_difference(encode_crush(a), encode_crush(b)).empty());

  // Later in the same crush: the steps first, then the peak.
  b.state.steps = 1500;
  b.state.peak_force = 2.75e5;
  const std::string d = crush_difference(encode_crush(a), encode_crush(b));
  CHECK(d.rfind("first differing field state.steps (1000 -> 1500); also state.peak_force (N/m) (250000 -> 275000)",
                0) == 0);
  CHECK(protocol_difference(encode_crush(a), encode_crush(b)) == "crush: " + d);

  // The settings, then the series as a whole.
  b = a;
  b.spec.settings.force_drop = 0.5;
  CHECK(crush_difference(encode_crush(a), encode_crush(b)) == "first differing field crush.force_drop (0.29999999999999999 -> 0.5)");
  b = a;
  b.spec.base.breakage.strength.sigma_t *= 2.0;
  CHECK(crush_difference(encode_crush(a), encode_crush(b)).find("first differing field series") == 0);
  b = a;
  b.state.stage = CrushStage::done;
  b.state.end = CrushEnd::split;
  b.spec.grain_index = 3;
  CHECK(crush_difference(encode_crush(a), encode_crush(b)) ==
        "first differing field state.stage (loading -> done); also state.end (none -> split), grain_index (0 -> 3)");
}

TEST_CASE("a crush against another test or a damaged blob is named, not compared") {
  const std::string c = encode_crush(grain());
  const std::string biax = encode_protocol({paper_spec('B', 1e6), BiaxialState{}, true});
  CHECK(protocol_difference(biax, c) == "another test -> a crush");
  CHECK(protocol_difference(c, biax) == "a crush -> another test");
  CHECK(crush_difference(c, c.substr(0, 10)).find("a crush blob does not decode") == 0);
}
