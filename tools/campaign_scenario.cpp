// The scenario a campaign command (run, plan) starts from: the file, or the
// embedded calibrated or literal campaign, with the command line's choices
// applied, so that `breccia plan` plans exactly what `breccia run` runs.
#include "commands.hpp"
#include "app/scenario.hpp"

namespace breccia::cli {

Scenario campaign_scenario(const CampaignChoice& c) {
  if (c.literal && !c.scenario.empty())
    throw CLI::ValidationError("--literal", "means the embedded literal campaign: give no scenario with it");
  Scenario sc = !c.scenario.empty() ? load_scenario(c.scenario)
              : c.literal           ? paper_literal_scenario()
                                    : paper_scenario();
  if (c.quick) sc = quick_scenario(sc);
  if (sc.test == TestKind::crush) {
    // A crush campaign's grains are its [crush] keys: the biaxial test's choices do not apply.
    const char* given = !c.series.empty() ? "--series" : !c.sigma3.empty() ? "--sigma3"
                      : c.seeds > 0       ? "--seeds"  : c.first_seed > 0  ? "--first-seed" : nullptr;
    if (given)
      throw CLI::ValidationError(given, std::string("does not apply to a crush campaign (test = \"crush\"): set "
                                                    "crush.diameters_m and crush.grains in ") + c.scenario);
  }
  if (sc.test == TestKind::oedometer && !c.sigma3.empty())
    throw CLI::ValidationError("--sigma3", std::string("does not apply to an oedometer campaign (test = "
                                                       "\"oedometer\"): set its stages' [oedometer] keys in ") +
                                               c.scenario);
  if (!c.series.empty()) {
    sc.series.clear();
    for (const auto& s : c.series) sc.series.push_back(series_code(s));
  }
  if (c.seeds > 0) sc.seeds = c.seeds;
  if (c.first_seed > 0) sc.first_seed = c.first_seed - 1;
  if (!c.sigma3.empty()) sc.sigma3_mpa = c.sigma3;
  // Two tests of one name would share a folder (app/scenario.hpp).
  if (const std::string why = repeated_series(sc.series); !why.empty() && !c.series.empty())
    throw CLI::ValidationError("--series", why);
  if (const std::string why = sigma3_clash(sc.sigma3_mpa); !why.empty() && !c.sigma3.empty())
    throw CLI::ValidationError("--sigma3", why);
  // A flag given wins over the scenario's simulation.simd; none keeps it.
  if (!c.simd.empty()) {
    const SimdLevel simd = c.simd == "scalar" ? SimdLevel::scalar : c.simd == "avx2" ? SimdLevel::avx2
                         : c.simd == "avx512" ? SimdLevel::avx512 : SimdLevel::automatic;
    sc.series_a.step.simd = sc.series_b.step.simd = sc.series_binf.step.simd = simd;
  }
  return sc;
}

}  // namespace breccia::cli
