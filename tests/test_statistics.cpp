#include <catch2/catch.hpp>

#include "granflow/flowrule/Statistics.hpp"

using namespace granflow::flowrule;

TEST_CASE("Student-t quantiles match tabulated values", "[statistics]") {
  // Tabulated two-sided 95 % points.
  CHECK(studentTQuantile(0.975, 1.0) == Approx(12.7062).epsilon(1e-5));
  CHECK(studentTQuantile(0.975, 10.0) == Approx(2.228139).epsilon(1e-6));
  CHECK(studentTQuantile(0.975, 30.0) == Approx(2.042272).epsilon(1e-6));
  CHECK(studentTQuantile(0.025, 30.0) == Approx(-2.042272).epsilon(1e-6));
  // Large dof tends to the normal: Phi(2) = 0.97725.
  CHECK(studentTSigmaMultiplier(2.0, 1e6) == Approx(2.0).epsilon(1e-4));
  CHECK(normalCdf(2.0) == Approx(0.9772498681).epsilon(1e-9));
  CHECK(studentTCdf(0.0, 5.0) == Approx(0.5));
}

TEST_CASE("Regularised incomplete beta has the known closed forms", "[statistics]") {
  // I_x(1, b) = 1 - (1 - x)^b ; I_x(a, 1) = x^a
  CHECK(regularizedIncompleteBeta(1.0, 3.0, 0.3) == Approx(1.0 - std::pow(0.7, 3.0)).epsilon(1e-13));
  CHECK(regularizedIncompleteBeta(2.5, 1.0, 0.6) == Approx(std::pow(0.6, 2.5)).epsilon(1e-13));
  CHECK_THROWS(regularizedIncompleteBeta(-1.0, 1.0, 0.5));
}
