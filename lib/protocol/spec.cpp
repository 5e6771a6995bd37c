#include "protocol/spec.hpp"

#include <cmath>

namespace breccia {
namespace {
// The paper's time steps (Tables 1 and 2), s: data of its two series, not
// defaults of dt, whose one default and one range are in step/config.hpp.
constexpr double kSeriesADt = 3.2e-4, kSeriesBDt = 1.52e-4;
}  // namespace

BiaxialSpec::BiaxialSpec() {
  step.dt = kSeriesADt;
  step.damp_t = 75.0;
  step.damp_r = 450.0;
}

BiaxialSpec paper_spec(char series, double sigma3_pa) {
  BiaxialSpec s;
  s.compaction.sigma3 = sigma3_pa;
  if (series == 'B' || series == 'b') {
    s.breakage.enabled = true;
    s.step.dt = kSeriesBDt;
    s.step.damp_t = 150.0;
    s.step.damp_r = 900.0;
  }
  return s;
}

void apply_stiffness_scale(BiaxialSpec& s, double s_k, bool bonds) {
  const double r = std::sqrt(s_k);
  if (!bonds) s.breakage.lambda /= s_k;
  s.material.kn *= s_k;
  s.material.ks *= s_k;
  s.step.dt /= r;
  s.step.damp_t *= r;
  s.step.damp_r *= r;
  s.stiffness_scale *= s_k;
}

void apply_strength_scale(BiaxialSpec& s, double alpha) {
  auto& k = s.breakage.strength;
  k.sigma_t /= alpha;
  k.sigma_c /= alpha;
  k.cohesion /= alpha;
  s.breakage.strength_scale *= alpha;
}

void make_unbreakable(BiaxialSpec& s) {
  // Finite (checkpoints refuse non-finite values) and far above any stress a
  // test can reach: 1e30 Pa.
  auto& k = s.breakage.strength;
  k.sigma_t = k.sigma_c = k.cohesion = 1e30;
  s.breakage.unbreakable = true;
  s.breakage.weibull = {};
}

const char* series_name(char code) {
  switch (code) {
    case 'A': return "A";
    case 'B': return "B";
    case 'I': return "B-inf";
  }
  return "?";
}

char series_code(const std::string& name) {
  if (name == "A") return 'A';
  if (name == "B") return 'B';
  if (name == "B-inf") return 'I';
  return 0;
}

}  // namespace breccia
