// The wall servo through shearing (docs/model.md section 8): with integral
// action the lateral stress stays at sigma3 while the sample dilates; the
// proportional servo alone keeps a steady error that grows with the contact
// stiffness (it needs an error to move the wall at all).
#include <doctest/doctest.h>

#include <string>

#include "app/campaign.hpp"
#include "app/scenario.hpp"

using namespace breccia;

namespace {

TestResult shear_a(double servo_integral, const std::string& dir) {
  Scenario sc = quick_scenario(paper_scenario());
  BiaxialSpec s = sc.test_spec('A', 1.0);
  s.boundary.servo_integral = servo_integral;
  return run_test(s, true, std::string(BRECCIA_BINARY_DIR) + "/" + dir, 1, 0, {});
}

}  // namespace

TEST_CASE("PI wall servo holds sigma3 within 1 % on average through shearing, the P servo does not") {
  const TestResult pi = shear_a(20.0, "test-servo-pi");
  const TestResult p = shear_a(0.0, "test-servo-p");
  REQUIRE(pi.error.empty());
  REQUIRE(p.error.empty());
  INFO("PI: mean " << pi.lateral_error_mean << ", at peak " << pi.lateral_error_at_peak << "; P: mean "
                   << p.lateral_error_mean << ", at peak " << p.lateral_error_at_peak);
  // The criterion of the calibrated campaign: within 1 % of sigma3 on average
  // (slip events make single-sample spikes; those are the max, reported apart).
  CHECK(pi.lateral_error_mean < 0.01);
  // The proportional servo's steady error is what the integral removes.
  CHECK(p.lateral_error_mean > 1.5 * pi.lateral_error_mean);
}
