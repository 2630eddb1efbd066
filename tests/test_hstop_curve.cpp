#include <catch2/catch.hpp>
#include <random>

#include "TestSupport.hpp"
#include "granflow/flowrule/Error.hpp"
#include "granflow/flowrule/HstopCurve.hpp"

using namespace granflow::flowrule;

namespace {
std::vector<HstopPoint> synthetic(const HstopCurve& truth, int n, double sigmaDeg, std::mt19937_64& rng,
                                  double hMin = 2.0, double hMax = 40.0) {
  std::normal_distribution<double> noise(0.0, sigmaDeg);
  std::vector<HstopPoint> pts;
  for (int i = 0; i < n; ++i) {
    const double H = hMin + (hMax - hMin) * i / (n - 1);
    pts.push_back({1.0, H, truth.thetaStopDeg(H) + noise(rng), 0.0});
  }
  return pts;
}
}  // namespace

TEST_CASE("Eq. 1 and its inverse agree", "[hstop]") {
  const HstopCurve c(19.40, 37.68, 1.65);
  for (double h : {0.5, 2.0, 4.42, 10.0, 40.0}) CHECK(c.hstop(c.thetaStopDeg(h)) == Approx(h).epsilon(1e-12));
  // The paper's AR = 1 row gives h_stop(25 deg) = 4.42 d (README, flow rule: reproduced).
  CHECK(c.hstop(25.0) == Approx(4.42).margin(0.005));
  CHECK(std::isinf(c.hstop(19.0)));
  CHECK(c.hstop(38.0) == 0.0);
  CHECK_THROWS_AS(HstopCurve(30.0, 25.0, 1.0), FlowruleError);
  CHECK_THROWS_AS(HstopCurve(20.0, 30.0, -1.0), FlowruleError);
}

TEST_CASE("h_stop fit recovers known parameters with honest error bars", "[hstop][fit]") {
  const HstopCurve truth(20.0, 36.0, 1.5);
  std::mt19937_64 rng(12345);
  const int trials = 200;
  int in1 = 0, in2 = 0, inA = 0;
  double meanT1 = 0.0;
  for (int t = 0; t < trials; ++t) {
    const auto pts = synthetic(truth, 32, 0.15, rng);
    const HstopFit fit = HstopCurve::fit(pts);
    REQUIRE(fit.leastSquares.converged);
    const double dof = fit.leastSquares.dof;
    in1 += granflow::test::withinTwoSigma(fit.parameters[0].value, fit.parameters[0].stdError, 20.0, dof);
    in2 += granflow::test::withinTwoSigma(fit.parameters[1].value, fit.parameters[1].stdError, 36.0, dof);
    inA += granflow::test::withinTwoSigma(fit.parameters[2].value, fit.parameters[2].stdError, 1.5, dof);
    meanT1 += fit.parameters[0].value / trials;
    // theta1 < every theta_stop < theta2
    for (const auto& p : pts) {
      CHECK(fit.curve.theta1Deg() < p.thetaStopDeg);
      CHECK(fit.curve.theta2Deg() > p.thetaStopDeg);
    }
  }
  CHECK(meanT1 == Approx(20.0).margin(0.05));
  for (int in : {in1, in2, inA}) {
    CHECK(in >= 0.90 * trials);
    CHECK(in <= 0.99 * trials);
  }
}

TEST_CASE("h_stop fit converges from automatic starts on the paper's curves", "[hstop][fit]") {
  // Each of Table 2's curves, sampled exactly, is recovered without any starting guess.
  const double rows[][3] = {{19.40, 37.68, 1.65}, {20.60, 43.74, 0.95}, {26.20, 40.80, 2.71},
                            {28.28, 60.99, 0.44}, {28.86, 53.48, 0.68}};
  for (const auto& r : rows) {
    const HstopCurve truth(r[0], r[1], r[2]);
    std::vector<HstopPoint> pts;
    for (double H : {1.0, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0, 30.0, 40.0})
      pts.push_back({1.0, H, truth.thetaStopDeg(H), 0.1});
    const HstopFit fit = HstopCurve::fit(pts);
    CHECK(fit.parameters[0].value == Approx(r[0]).margin(1e-4));
    CHECK(fit.parameters[1].value == Approx(r[1]).margin(1e-3));
    CHECK(fit.parameters[2].value == Approx(r[2]).epsilon(1e-4));
  }
}

TEST_CASE("h_stop fit says when the data cannot constrain a parameter", "[hstop][fit]") {
  // Only thick layers: theta1 is pinned, but theta2 and A are not separately identifiable.
  const HstopCurve truth(20.0, 36.0, 1.5);
  std::mt19937_64 rng(7);
  const auto pts = synthetic(truth, 10, 0.3, rng, 30.0, 40.0);
  const HstopFit fit = HstopCurve::fit(pts);
  CHECK_FALSE(fit.wellConstrained());
  bool flagged = false;
  for (const auto& p : fit.parameters) if (!p.constrained) { flagged = true; CHECK_FALSE(p.note.empty()); }
  CHECK(flagged);
}

TEST_CASE("h_stop fit refuses too few points", "[hstop][fit]") {
  std::vector<HstopPoint> pts{{1.0, 5.0, 25.0, 0.1}, {1.0, 10.0, 22.0, 0.1}, {1.0, 20.0, 21.0, 0.1}};
  CHECK_THROWS_WITH(HstopCurve::fit(pts), Catch::Contains("need at least 4"));
  pts.push_back({1.0, -1.0, 20.0, 0.1});
  CHECK_THROWS_WITH(HstopCurve::fit(pts), Catch::Contains("must be > 0"));
}

TEST_CASE("h_stop prediction errors follow the covariance", "[hstop]") {
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  cov(2, 2) = 0.01;  // A only: h_stop is linear in A, so sigma_h = h_stop * sigma_A / A
  const HstopCurve c(20.0, 36.0, 1.5, cov);
  CHECK(c.hstopStdError(25.0) == Approx(c.hstop(25.0) * 0.1 / 1.5).epsilon(1e-10));
}

TEST_CASE("h_stop fit of thin layers whose curve does not yet bend flags theta1 instead of failing", "[hstop][fit]") {
  // A smoke-size AR 1.5 set: theta_stop still falls steeply at the thickest layer, so the best
  // fit drives theta1 to 0; the fit used to step so far that theta1 became exactly 0 and the
  // curve refused it (760 of 3000 such random sets threw; a smoke campaign ended with no fit).
  const std::vector<HstopPoint> pts{{1.5, 1.5, 33.29, 0.13}, {1.5, 3.0, 32.04, 0.39}, {1.5, 5.0, 31.43, 0.18}, {1.5, 9.0, 28.14, 0.16}};
  const HstopFit fit = HstopCurve::fit(pts);
  REQUIRE(fit.parameters.size() == 3);
  CHECK_FALSE(fit.parameters[0].constrained);
  CHECK_THAT(fit.parameters[0].note, Catch::Contains("runs to 0 deg"));
  CHECK(fit.curve.theta1Deg() > 0.0);
  CHECK(fit.curve.theta1Deg() < 28.14);
  // In the measured range the curve still follows the points to about their error bars.
  for (const auto& p : pts) CHECK(fit.curve.thetaStopDeg(p.H) == Approx(p.thetaStopDeg).margin(4.0 * p.thetaStopErr + 0.3));
}
