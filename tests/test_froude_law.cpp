#include <catch2/catch.hpp>
#include <random>

#include "TestSupport.hpp"
#include "granflow/flowrule/Error.hpp"
#include "granflow/flowrule/FroudeLaw.hpp"
#include "granflow/flowrule/PjfrLaw.hpp"

using namespace granflow::flowrule;

namespace {
// Steady flows obeying Fr = beta h/h_stop - gamma exactly, with Gaussian noise on u.
std::vector<SteadyPoint> steadyFlows(const HstopCurve& c, double beta, double gamma, double sigmaU,
                                     std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, sigmaU);
  std::vector<SteadyPoint> pts;
  for (double theta : {23.0, 24.0, 25.0, 26.0, 27.0})
    for (double h : {12.0, 17.0, 22.0, 27.0, 32.0, 37.0, 42.0}) {
      const double fr = beta * h / c.hstop(theta) - gamma;
      pts.push_back({1.0, theta, h, h, fr * std::sqrt(h) + noise(rng), 0.0, 0.0});
    }
  return pts;
}
}  // namespace

TEST_CASE("Froude fit recovers beta (and gamma) with honest error bars", "[froude][fit]") {
  const HstopCurve c(19.40, 37.68, 1.65);
  std::mt19937_64 rng(99);
  for (const bool withGamma : {false, true}) {
    const double gamma = withGamma ? 0.05 : 0.0;
    int inBeta = 0, inGamma = 0;
    const int trials = 250;
    for (int t = 0; t < trials; ++t) {
      const auto pts = steadyFlows(c, 0.219, gamma, 0.05, rng);
      REQUIRE(pts.size() >= 30);
      const LineFit f = FroudeLaw::fit(pts, c, withGamma);
      const double dof = f.leastSquares.dof;
      inBeta += granflow::test::withinTwoSigma(f.law.beta(), f.parameters[0].stdError, 0.219, dof);
      if (withGamma)
        inGamma += granflow::test::withinTwoSigma(f.law.gamma(), f.parameters[1].stdError, gamma, dof);
    }
    CHECK(inBeta >= 0.90 * trials);
    CHECK(inBeta <= 0.99 * trials);
    if (withGamma) {
      CHECK(inGamma >= 0.90 * trials);
      CHECK(inGamma <= 0.99 * trials);
    }
  }
}

TEST_CASE("Froude prediction error is the delta method on (beta, gamma)", "[froude]") {
  Eigen::Matrix2d cov;
  cov << 1e-4, -2e-5, -2e-5, 4e-4;
  const FroudeLaw law(0.2, 0.1, cov, true);
  const double x = 3.0;
  CHECK(law.froude(x) == Approx(0.5));
  CHECK(law.froudeStdError(x) == Approx(std::sqrt(9e-4 + 4e-4 + 2 * 3.0 * 2e-5)).epsilon(1e-12));
}

TEST_CASE("Froude fit refuses flows at or below theta1", "[froude]") {
  const HstopCurve c(19.40, 37.68, 1.65);
  std::vector<SteadyPoint> pts{{1.0, 19.0, 20.0, 20.0, 1.0}, {1.0, 25.0, 20.0, 20.0, 1.0},
                               {1.0, 26.0, 20.0, 20.0, 1.0}};
  CHECK_THROWS_WITH(FroudeLaw::fit(pts, c, false), Catch::Contains("below theta1"));
}

TEST_CASE("PJFR fit recovers beta_PJFR", "[pjfr][fit]") {
  const HstopCurve c(19.40, 37.68, 1.65);
  const PjfrLaw truth(0.15, 0.0, c);
  std::vector<SteadyPoint> pts;
  for (double theta : {23.0, 25.0, 27.0})
    for (double h : {12.0, 20.0, 30.0, 40.0})
      pts.push_back({1.0, theta, h, h, truth.froude(h, theta) * std::sqrt(h)});
  const LineFit f = PjfrLaw::fit(pts, c);
  CHECK(f.law.beta() == Approx(0.15).epsilon(1e-10));
}

#include "granflow/flowrule/CampaignFit.hpp"

TEST_CASE("A campaign's steady rows outside (theta1, theta2) of its h_stop fit are left out and named", "[froude][fit]") {
  // Stopping points on Eq. 1 (Table 2's AR 1 row, small scatter), steady flows on Eq. 2 with
  // beta = 0.219, and one steady row at 40 deg: above theta2 = 37.68 deg, where h_stop = 0.
  const HstopCurve c(19.40, 37.68, 1.65);
  std::vector<HstopPoint> hstop;
  int k = 0;
  for (double H : {2.0, 4.0, 6.0, 9.0, 13.0, 20.0, 30.0}) hstop.push_back({1.0, H, c.thetaStopDeg(H) + 0.05 * ((k++ % 3) - 1), 0.1});
  std::mt19937_64 rng(7);
  auto steady = steadyFlows(c, 0.219, 0.0, 0.02, rng);
  steady.push_back({1.0, 40.0, 20.0, 20.0, 30.0, 0.0, 0.0});
  const CampaignFit fit = fitCampaign(steady, hstop, false);
  REQUIRE(fit.perAR.size() == 1);
  const ArFit& f = fit.perAR[0];
  CHECK(f.steadyPoints.size() == steady.size() - 1);
  REQUIRE(f.excludedSteady.size() == 1);
  CHECK(f.excludedSteady[0].thetaDeg == 40.0);
  REQUIRE(f.exclusions.size() == 1);
  CHECK_THAT(f.exclusions[0], Catch::Contains("theta = 40 deg") && Catch::Contains("at or above theta2"));
  CHECK(f.froude.law.beta() == Approx(0.219).epsilon(0.02));
  // Too few rows left inside: the error says which were left out and why.
  std::vector<SteadyPoint> few{steady[0], steady[1], steady.back()};
  CHECK_THROWS_WITH(fitCampaign(few, hstop, false), Catch::Contains("too few") && Catch::Contains("theta = 40 deg"));
}
