#include "protocol/spec.hpp"

namespace breccia {

BiaxialSpec::BiaxialSpec() {
  step.dt = 3.2e-4;
  step.damp_t = 75.0;
  step.damp_r = 450.0;
}

BiaxialSpec paper_spec(char series, double sigma3_pa) {
  BiaxialSpec s;
  s.compaction.sigma3 = sigma3_pa;
  if (series == 'B' || series == 'b') {
    s.breakage.enabled = true;
    s.step.dt = 1.52e-4;
    s.step.damp_t = 150.0;
    s.step.damp_r = 900.0;
  }
  return s;
}

}  // namespace breccia
