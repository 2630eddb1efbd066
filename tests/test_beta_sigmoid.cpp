#include <catch2/catch.hpp>
#include <random>

#include "TestSupport.hpp"
#include "granflow/flowrule/BetaSigmoid.hpp"
#include "granflow/flowrule/Calibration.hpp"

using namespace granflow::flowrule;

TEST_CASE("An unweighted fit of Table 2's beta reproduces the paper's Eq. 4", "[sigmoid][paper]") {
  std::vector<double> ar, beta;
  for (const auto& row : embeddedCalibration().rows()) {
    ar.push_back(row.AR);
    beta.push_back(row.beta);
  }
  const SigmoidFit fit = BetaSigmoid::fit(ar, beta);
  CHECK(fit.sigmoid.A0() == Approx(1.456).margin(0.005));
  CHECK(fit.sigmoid.A1() == Approx(0.221).margin(0.005));
  CHECK(fit.sigmoid.A2() == Approx(0.530).margin(0.005));
  CHECK(fit.sigmoid.p() == Approx(18.1).margin(0.5));
  // The paper's published (rounded) parameters lie within about 1.5 standard errors.
  CHECK(std::fabs(fit.sigmoid.A0() - 1.46) < 3.0 * fit.parameters[0].stdError);
  // The embedded calibration carries this refit.
  REQUIRE(embeddedCalibration().sigmoid());
  CHECK(embeddedCalibration().sigmoid()->A0() == Approx(fit.sigmoid.A0()).epsilon(1e-9));
}

TEST_CASE("Sigmoid fit recovers known parameters with honest error bars", "[sigmoid][fit]") {
  const BetaSigmoid truth(1.6, 0.22, 0.53, 8.0);
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> noise(0.0, 0.01);
  const int trials = 200;
  int in[4] = {0, 0, 0, 0};
  for (int t = 0; t < trials; ++t) {
    std::vector<double> ar, beta;
    for (int i = 0; i < 36; ++i) {
      const double a = 1.0 + 2.0 * i / 35.0;
      ar.push_back(a);
      beta.push_back(truth.beta(a) + noise(rng));
    }
    const SigmoidFit f = BetaSigmoid::fit(ar, beta);
    const double trueValues[4] = {1.6, 0.22, 0.53, 8.0};
    for (int j = 0; j < 4; ++j)
      in[j] += granflow::test::withinTwoSigma(f.parameters[j].value, f.parameters[j].stdError,
                                              trueValues[j], f.leastSquares.dof);
  }
  for (int j = 0; j < 4; ++j) {
    INFO("parameter " << j);
    CHECK(in[j] >= 0.90 * trials);
    CHECK(in[j] <= 0.99 * trials);
  }
}

TEST_CASE("Sigmoid prediction error and gradient", "[sigmoid]") {
  const BetaSigmoid s(1.46, 0.22, 0.53, 17.83);
  CHECK(s.beta(1.46) == Approx(0.5 * (0.22 + 0.53)));
  // gradient by finite differences
  const double h = 1e-6;
  const BetaSigmoid sp(1.46 + h, 0.22, 0.53, 17.83), sm(1.46 - h, 0.22, 0.53, 17.83);
  CHECK(s.gradient(1.5)[0] == Approx((sp.beta(1.5) - sm.beta(1.5)) / (2 * h)).epsilon(1e-6));
  const BetaSigmoid pp(1.46, 0.22, 0.53, 17.83 + h), pm(1.46, 0.22, 0.53, 17.83 - h);
  CHECK(s.gradient(1.5)[3] == Approx((pp.beta(1.5) - pm.beta(1.5)) / (2 * h)).epsilon(1e-6));
  CHECK_THROWS(BetaSigmoid::fit({1.0, 2.0, 3.0}, {0.2, 0.3, 0.5}));
}
