#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "granflow/flowrule/Calibration.hpp"
#include "granflow/flowrule/Error.hpp"
#include "granflow/flowrule/FrictionLaw.hpp"

using namespace granflow::flowrule;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

TEST_CASE("Steady state round trip: mu_b(h, Fr = beta h/h_stop) = tan theta for every row", "[calibration][friction]") {
  const Calibration& cal = embeddedCalibration();
  FlowRuleOptions rowsBeta;
  rowsBeta.betaSource = BetaSource::Rows;
  for (const auto& row : cal.rows()) {
    const LocalFlowRule rule = cal.at(row.AR, rowsBeta);
    CHECK(rule.beta() == row.beta);
    const FlowRuleFriction eq7(rule);
    const PouliquenForterreFriction pf(rule, 1e-3);
    for (double theta = row.theta1Deg + 0.5; theta < std::min(row.theta2Deg, 45.0); theta += 1.7) {
      const double hs = rule.hstop(theta);
      CHECK(rule.hstop(theta) == Approx(row.curve().hstop(theta)).epsilon(1e-12));
      for (double factor : {1.0, 1.5, 3.0, 10.0}) {
        const double h = factor * hs;
        const BasalState s{h, row.beta * h / hs, std::cos(theta * kDeg)};
        CHECK(std::fabs(eq7.mu(s) - std::tan(theta * kDeg)) < 1e-12);
        CHECK(std::fabs(pf.mu(s) - std::tan(theta * kDeg)) < 1e-12);
        if (factor > 1.0) CHECK(pf.branch(s) == FrictionBranch::Dynamic);
      }
    }
  }
}

TEST_CASE("Round trip holds with gamma too", "[calibration][friction]") {
  FlowRuleOptions opt;
  opt.betaSource = BetaSource::Rows;
  opt.gammaOverride = 0.08;
  const LocalFlowRule rule = embeddedCalibration().at(1.5, opt);
  const FlowRuleFriction eq7(rule);
  for (double theta : {27.0, 30.0, 33.0}) {
    const double hs = rule.hstop(theta);
    const double h = 2.0 * hs;
    const BasalState s{h, rule.beta() * h / hs - 0.08, 1.0};
    CHECK(std::fabs(eq7.mu(s) - std::tan(theta * kDeg)) < 1e-12);
  }
}

TEST_CASE("Interpolation keeps h_stop(theta, AR) monotone in AR between rows", "[calibration]") {
  const Calibration& cal = embeddedCalibration();
  const auto& rows = cal.rows();
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    for (double theta = rows[k].theta1Deg + 0.3; theta < 50.0; theta += 0.5) {
      const double h0 = cal.at(rows[k].AR).hstop(theta);
      const double h1 = cal.at(rows[k + 1].AR).hstop(theta);
      if (!std::isfinite(h0) || !std::isfinite(h1)) continue;
      const double sign = h1 >= h0 ? 1.0 : -1.0;
      double prev = h0;
      for (int i = 1; i <= 20; ++i) {
        const double ar = rows[k].AR + (rows[k + 1].AR - rows[k].AR) * i / 20.0;
        const double h = cal.at(ar).hstop(theta);
        INFO("AR " << ar << " theta " << theta);
        CHECK(sign * (h - prev) >= -1e-9 * (1.0 + std::fabs(h)));
        prev = h;
      }
      CHECK(prev == Approx(h1).epsilon(1e-9));
    }
  }
  // docs/physics.md §3's counter-example (independent PCHIP: 6.6d, 8.1d, 6.0d at AR 2.0, 2.2, 2.5).
  const double a = cal.at(2.0).hstop(32.0), b = cal.at(2.2).hstop(32.0), c = cal.at(2.5).hstop(32.0);
  CHECK(((a >= b && b >= c) || (a <= b && b <= c)));
}

TEST_CASE("Outside the calibrated AR range is an error unless extrapolation is asked for", "[calibration]") {
  const Calibration& cal = embeddedCalibration();
  CHECK_THROWS_WITH(cal.at(3.5), Catch::Contains("outside the calibrated range"));
  CHECK_THROWS_AS(cal.at(0.9), FlowruleError);
  FlowRuleOptions opt;
  opt.extrapolate = true;
  CHECK(cal.at(3.5, opt).tanTheta1() == Approx(std::tan(28.86 * kDeg)));
}

TEST_CASE("Beta comes from the sigmoid when the calibration has one", "[calibration]") {
  const Calibration& cal = embeddedCalibration();
  CHECK(cal.at(1.45).beta() == Approx(cal.sigmoid()->beta(1.45)));
  std::vector<CalibrationRow> rows(cal.rows().begin(), cal.rows().begin() + 3);
  const Calibration small = Calibration::withRefittedSigmoid(rows, "three rows");
  CHECK_FALSE(small.sigmoid());
  CHECK(small.at(1.05).beta() == Approx(0.5 * (0.219 + 0.231)));
}

TEST_CASE("Calibration rejects inconsistent rows", "[calibration]") {
  CalibrationRow r;
  r.AR = 1.0; r.theta1Deg = 30.0; r.theta2Deg = 25.0; r.A = 1.0; r.beta = 0.2;
  CHECK_THROWS_WITH(Calibration({r}, std::nullopt, "bad"), Catch::Contains("theta1 < theta2"));
  r.theta2Deg = 35.0;
  CHECK_THROWS_WITH(Calibration({r, r}, std::nullopt, "dup"), Catch::Contains("appears twice"));
  r.beta = -0.1;
  CHECK_THROWS_WITH(Calibration({r}, std::nullopt, "neg"), Catch::Contains("beta must be > 0"));
}
