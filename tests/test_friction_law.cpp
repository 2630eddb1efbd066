#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "granflow/flowrule/Error.hpp"
#include "granflow/flowrule/FrictionLaw.hpp"

using namespace granflow::flowrule;

namespace { constexpr double kDeg = std::numbers::pi / 180.0; }

TEST_CASE("Pouliquen-Forterre law is continuous at its branch points", "[friction]") {
  for (const double gamma : {0.0, 0.05}) {
    FlowRuleOptions opt;
    opt.gammaOverride = gamma;
    for (const double ar : {1.0, 1.45, 3.0}) {
      const PouliquenForterreFriction pf(embeddedCalibration().at(ar, opt), 1e-3);
      const double frc = pf.froudeSwitch();
      CHECK(frc == Approx(pf.rule().beta() - gamma));
      for (double h : {0.5, 3.0, 10.0, 50.0}) {
        const double below = pf.mu({h, frc * (1.0 - 1e-12), 1.0});
        const double above = pf.mu({h, frc, 1.0});
        CHECK(std::fabs(below - above) < 1e-9);
        CHECK(above == Approx(pf.rule().muStop(h)).epsilon(1e-12));  // at Fr_c, mu = mu_stop(h)
        // Fr -> 0+: tends to mu_start, the static threshold. With kappa = 1e-3 the limit is
        // out of reach of doubles ((1e-300)^1e-3 = 0.5), so check it with a larger kappa.
        const PouliquenForterreFriction steep(pf.rule(), 0.05);
        CHECK(std::fabs(steep.mu({h, 1e-300, 1.0}) - steep.muStatic(h)) < 1e-12);
        CHECK(pf.mu({h, 0.0, 1.0}) == pf.muStatic(h));
        CHECK(pf.branch({h, 0.0, 1.0}) == FrictionBranch::Static);
        CHECK(pf.branch({h, 0.5 * frc, 1.0}) == FrictionBranch::Intermediate);
      }
    }
  }
}

TEST_CASE("Default theta3 is theta1 + 1.2 deg", "[friction]") {
  const LocalFlowRule r = embeddedCalibration().at(1.0);
  CHECK(r.startOffset() == Approx(std::tan(20.6 * kDeg) - std::tan(19.4 * kDeg)).epsilon(1e-12));
  FlowRuleOptions opt;
  opt.theta3OffsetDeg = 2.0;
  CHECK(embeddedCalibration().at(1.0, opt).muStart(1e9) == Approx(std::tan(21.4 * kDeg)).epsilon(1e-8));
}

TEST_CASE("Eq. 7 tends to tan theta1 as Fr -> 0 and to tan theta2 as h -> 0", "[friction]") {
  const FlowRuleFriction eq7(embeddedCalibration().at(1.0));
  CHECK(eq7.mu({10.0, 0.0, 1.0}) == Approx(std::tan(19.40 * kDeg)));
  CHECK(eq7.mu({1e-12, 0.5, 1.0}) == Approx(std::tan(37.68 * kDeg)).epsilon(1e-9));
  // mu grows with Fr at fixed h
  CHECK(eq7.mu({10.0, 0.5, 1.0}) > eq7.mu({10.0, 0.2, 1.0}));
}

TEST_CASE("Voellmy adds u^2/(xi h cos theta)", "[friction]") {
  const VoellmyFriction v(0.2, 500.0, 9.81);
  const double h = 2.0, u = 10.0, cosT = std::cos(30.0 * kDeg);
  const double fr = u / std::sqrt(9.81 * h);
  CHECK(v.mu({h / 1e-3, fr, cosT}) == Approx(0.2 + u * u / (500.0 * h * cosT)).epsilon(1e-12));
  CHECK(v.muStatic(1.0) == 0.2);
}

TEST_CASE("Friction law factory and names", "[friction]") {
  FrictionLawSpec spec;
  for (const auto& name : frictionLawNames()) {
    spec.kind = parseFrictionLawKind(name);
    const auto law = makeFrictionLaw(spec, embeddedCalibration());
    CHECK(law->name() == name);
    CHECK_FALSE(law->describe().empty());
  }
  CHECK_THROWS_WITH(parseFrictionLawKind("mohr"), Catch::Contains("allowed: coulomb, voellmy"));
  spec.kind = FrictionLawKind::Coulomb;
  spec.mu = -1.0;
  CHECK_THROWS_AS(makeFrictionLaw(spec, embeddedCalibration()), FlowruleError);
}

TEST_CASE("Every law's batch evaluation equals its one-state evaluation bit for bit, on every branch", "[friction]") {
  // States across the branches: at rest, the intermediate branch, around the switch Fr = beta - gamma,
  // dynamic, thin and thick layers, flat and steep beds.
  std::vector<BasalState> states;
  std::vector<double> thick;
  for (const double h : {0.3, 1.0, 4.4, 20.0, 300.0})
    for (const double fr : {0.0, 1e-9, 0.01, 0.05, 0.1, 0.2, 0.25, 0.5, 1.3, 7.0})
      for (const double c : {1.0, 0.8}) {
        states.push_back({h, fr, c});
        thick.push_back(h);
      }
  for (const auto kind : {FrictionLawKind::Coulomb, FrictionLawKind::Voellmy, FrictionLawKind::Eq7, FrictionLawKind::PouliquenForterre})
    for (const double ar : {1.0, 1.5, 3.0}) {
      FrictionLawSpec spec;
      spec.kind = kind;
      spec.AR = ar;
      const auto law = makeFrictionLaw(spec, embeddedCalibration());
      std::vector<double> batch(states.size(), -1.0), staticBatch(states.size(), -1.0);
      law->muBatch(states.data(), states.size(), batch.data());
      law->muStaticBatch(thick.data(), thick.size(), staticBatch.data());
      int differ = 0, intermediate = 0;
      for (std::size_t k = 0; k < states.size(); ++k) {
        differ += batch[k] != law->mu(states[k]) || staticBatch[k] != law->muStatic(thick[k]);
        intermediate += law->branch(states[k]) == FrictionBranch::Intermediate;
      }
      INFO(law->describe());
      CHECK(differ == 0);
      if (kind == FrictionLawKind::PouliquenForterre) CHECK(intermediate > 10);  // the pow branch is exercised
    }
}
