#pragma once
// Basal friction mu_b for the shallow granular equations (paper Eqs. 5-6), the only face of
// flowrule that shallow/ uses. Every law is dimensionless: it sees the local thickness in
// particle diameters and the Froude number Fr = |u|/sqrt(g h) exactly as the calibration
// defines it (not u/sqrt(g h cos theta)).
//
// Laws:
//  coulomb             mu_b = mu                                   (analytic tests)
//  voellmy             mu_b = mu + u^2/(xi h cos theta) = mu + g Fr^2/(xi cos theta)
//  eq7                 paper Eq. 7: mu_b = mu_stop(beta h/(Fr + gamma)), i.e.
//                      tan th1 + (tan th2 - tan th1)/(beta h/(A d (Fr + gamma)) + 1)
//  pouliquen_forterre  Pouliquen & Forterre (2002) with the switch at Fr = beta - gamma:
//                      Fr >= beta - gamma:  as eq7 (dynamic)
//                      0 < Fr < beta - gamma: (Fr/(beta - gamma))^kappa (mu_stop - mu_start) + mu_start
//                      Fr = 0: static, holds up to mu_start(h) = mu_stop(h) + tan th3 - tan th1
// The shape-dependent laws take their theta1, theta2, A, beta, gamma, theta3 at the
// material's AR from a Calibration (see Calibration.hpp for the interpolation).
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "granflow/flowrule/Calibration.hpp"

namespace granflow::flowrule {

struct BasalState {
  double hOverD = 0.0;    ///< local thickness in particle diameters
  double froude = 0.0;    ///< |u| / sqrt(g h), >= 0
  double cosTheta = 1.0;  ///< cosine of the local slope
};

enum class FrictionBranch { Coulomb, Voellmy, Dynamic, Intermediate, Static };
std::string_view branchName(FrictionBranch branch);

class FrictionLaw {
 public:
  virtual ~FrictionLaw() = default;
  /// The friction coefficient of moving material (froude > 0), or of the Fr -> 0+ limit.
  virtual double mu(const BasalState& s) const = 0;
  virtual FrictionBranch branch(const BasalState& s) const = 0;
  /// The largest friction coefficient material at rest (Fr = 0) of thickness h can mobilise:
  /// a layer whose driving stress stays below this does not start.
  virtual double muStatic(double hOverD) const = 0;
  /// mu of n states, out[k] = mu(s[k]) bit for bit: one call for all the moving cells of a step
  /// (the shape-dependent laws run their own formula in the loop instead of n virtual calls).
  virtual void muBatch(const BasalState* s, std::size_t n, double* out) const;
  /// muStatic of n thicknesses, out[k] = muStatic(hOverD[k]) bit for bit.
  virtual void muStaticBatch(const double* hOverD, std::size_t n, double* out) const;
  virtual std::string name() const = 0;
  /// One line with the law's parameters, for reports and output files.
  virtual std::string describe() const = 0;
};

enum class FrictionLawKind { Coulomb, Voellmy, Eq7, PouliquenForterre };
/// The scene names, in FrictionLawKind order: coulomb, voellmy, eq7, pouliquen_forterre.
const std::vector<std::string>& frictionLawNames();
/// Throws FlowruleError naming the allowed names.
FrictionLawKind parseFrictionLawKind(std::string_view name);

struct FrictionLawSpec {
  FrictionLawKind kind = FrictionLawKind::PouliquenForterre;
  double mu = 0.4;          ///< coulomb, voellmy
  double xi = 1000.0;       ///< voellmy turbulence coefficient, m/s^2
  double gravity = 9.81;    ///< m/s^2 (voellmy)
  double AR = 1.0;          ///< eq7, pouliquen_forterre
  double kappa = 1e-3;      ///< pouliquen_forterre intermediate-branch exponent
  FlowRuleOptions flowRule;
};

/// Builds the law; shape-dependent ones read `calibration`. Throws FlowruleError on
/// out-of-range parameters.
std::unique_ptr<FrictionLaw> makeFrictionLaw(const FrictionLawSpec& spec,
                                             const Calibration& calibration);

class CoulombFriction final : public FrictionLaw {
 public:
  explicit CoulombFriction(double mu);
  double mu(const BasalState&) const override { return mu_; }
  FrictionBranch branch(const BasalState&) const override { return FrictionBranch::Coulomb; }
  double muStatic(double) const override { return mu_; }
  std::string name() const override { return "coulomb"; }
  std::string describe() const override;

 private:
  double mu_;
};

class VoellmyFriction final : public FrictionLaw {
 public:
  VoellmyFriction(double mu, double xi, double gravity);
  double mu(const BasalState& s) const override {
    return mu_ + gOverXi_ * s.froude * s.froude / s.cosTheta;
  }
  FrictionBranch branch(const BasalState&) const override { return FrictionBranch::Voellmy; }
  double muStatic(double) const override { return mu_; }
  std::string name() const override { return "voellmy"; }
  std::string describe() const override;

 private:
  double mu_, xi_, gOverXi_;
};

/// Paper Eq. 7.
class FlowRuleFriction final : public FrictionLaw {
 public:
  explicit FlowRuleFriction(const LocalFlowRule& rule) : rule_(rule) {}
  double mu(const BasalState& s) const override { return dynamicMu(rule_, s.hOverD, s.froude); }
  FrictionBranch branch(const BasalState&) const override { return FrictionBranch::Dynamic; }
  double muStatic(double h) const override { return dynamicMu(rule_, h, 0.0); }
  void muBatch(const BasalState* s, std::size_t n, double* out) const override;
  void muStaticBatch(const double* hOverD, std::size_t n, double* out) const override;
  std::string name() const override { return "eq7"; }
  std::string describe() const override;
  const LocalFlowRule& rule() const { return rule_; }

  /// mu_stop(beta h/(Fr + gamma)); tan theta1 where Fr + gamma <= 0.
  static double dynamicMu(const LocalFlowRule& rule, double h, double froude) {
    const double f = froude + rule.gamma();
    if (!(f > 0.0)) return rule.tanTheta1();
    return rule.muStop(rule.beta() * h / f);
  }

 private:
  LocalFlowRule rule_;
};

/// Pouliquen & Forterre (2002).
class PouliquenForterreFriction final : public FrictionLaw {
 public:
  PouliquenForterreFriction(const LocalFlowRule& rule, double kappa);
  double mu(const BasalState& s) const override;
  FrictionBranch branch(const BasalState& s) const override;
  double muStatic(double h) const override { return rule_.muStart(h); }
  void muBatch(const BasalState* s, std::size_t n, double* out) const override;
  void muStaticBatch(const double* hOverD, std::size_t n, double* out) const override;
  std::string name() const override { return "pouliquen_forterre"; }
  std::string describe() const override;
  const LocalFlowRule& rule() const { return rule_; }
  /// Fr where the dynamic branch ends: beta - gamma (the flow rule at h = h_stop).
  double froudeSwitch() const { return froudeSwitch_; }

 private:
  double muOf(const BasalState& s) const;
  LocalFlowRule rule_;
  double kappa_;
  double froudeSwitch_;
};

}  // namespace granflow::flowrule
