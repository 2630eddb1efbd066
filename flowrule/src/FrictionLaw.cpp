#include "granflow/flowrule/FrictionLaw.hpp"

#include <cmath>
#include <sstream>

#include "granflow/flowrule/Error.hpp"

namespace granflow::flowrule {

std::string_view branchName(FrictionBranch branch) {
  switch (branch) {
    case FrictionBranch::Coulomb: return "coulomb";
    case FrictionBranch::Voellmy: return "voellmy";
    case FrictionBranch::Dynamic: return "dynamic";
    case FrictionBranch::Intermediate: return "intermediate";
    case FrictionBranch::Static: return "static";
  }
  return "?";
}

const std::vector<std::string>& frictionLawNames() {
  static const std::vector<std::string> names{"coulomb", "voellmy", "eq7", "pouliquen_forterre"};
  return names;
}

FrictionLawKind parseFrictionLawKind(std::string_view name) {
  const auto& names = frictionLawNames();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<FrictionLawKind>(i);
  std::string allowed;
  for (const auto& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
  throw FlowruleError("unknown friction law '" + std::string(name) + "' (allowed: " + allowed + ")");
}

CoulombFriction::CoulombFriction(double mu) : mu_(mu) {
  if (!(mu >= 0.0 && mu < 10.0))
    throw FlowruleError("coulomb friction: mu must be in [0, 10) (got " + std::to_string(mu) + ")");
}

std::string CoulombFriction::describe() const {
  std::ostringstream s;
  s << "coulomb mu=" << mu_;
  return s.str();
}

VoellmyFriction::VoellmyFriction(double mu, double xi, double gravity)
    : mu_(mu), xi_(xi), gOverXi_(gravity / xi) {
  if (!(mu >= 0.0 && mu < 10.0))
    throw FlowruleError("voellmy friction: mu must be in [0, 10) (got " + std::to_string(mu) + ")");
  if (!(xi > 0.0) || !std::isfinite(xi))
    throw FlowruleError("voellmy friction: xi must be > 0 m/s^2 (got " + std::to_string(xi) + ")");
  if (!(gravity > 0.0)) throw FlowruleError("voellmy friction: gravity must be > 0");
}

std::string VoellmyFriction::describe() const {
  std::ostringstream s;
  s << "voellmy mu=" << mu_ << " xi=" << xi_ << " m/s^2";
  return s.str();
}

namespace {
std::string describeRule(const std::string& law, const LocalFlowRule& r) {
  std::ostringstream s;
  s << law << " AR=" << r.AR() << " tan(theta1)=" << r.tanTheta1()
    << " tan(theta2)=" << r.tanTheta2() << " beta=" << r.beta() << " gamma=" << r.gamma();
  return s.str();
}
}  // namespace

std::string FlowRuleFriction::describe() const { return describeRule("eq7", rule_); }

PouliquenForterreFriction::PouliquenForterreFriction(const LocalFlowRule& rule, double kappa)
    : rule_(rule), kappa_(kappa), froudeSwitch_(rule.beta() - rule.gamma()) {
  if (!(kappa > 0.0 && kappa <= 1.0))
    throw FlowruleError("pouliquen_forterre: kappa must be in (0, 1] (got " + std::to_string(kappa) + ")");
}

// Inline here, so that mu and muBatch compile to the same arithmetic. mu_start is mu_stop plus
// the offset (LocalFlowRule::muStart), so mu_stop is evaluated once.
inline double PouliquenForterreFriction::muOf(const BasalState& s) const {
  if (s.froude >= froudeSwitch_) return FlowRuleFriction::dynamicMu(rule_, s.hOverD, s.froude);
  const double stop = rule_.muStop(s.hOverD);
  const double start = stop + rule_.startOffset();
  if (!(s.froude > 0.0)) return start;
  return std::pow(s.froude / froudeSwitch_, kappa_) * (stop - start) + start;
}

double PouliquenForterreFriction::mu(const BasalState& s) const { return muOf(s); }

void PouliquenForterreFriction::muBatch(const BasalState* s, std::size_t n, double* out) const {
  for (std::size_t k = 0; k < n; ++k) out[k] = muOf(s[k]);
}

void PouliquenForterreFriction::muStaticBatch(const double* hOverD, std::size_t n, double* out) const {
  for (std::size_t k = 0; k < n; ++k) out[k] = rule_.muStart(hOverD[k]);
}

void FlowRuleFriction::muBatch(const BasalState* s, std::size_t n, double* out) const {
  for (std::size_t k = 0; k < n; ++k) out[k] = dynamicMu(rule_, s[k].hOverD, s[k].froude);
}

void FlowRuleFriction::muStaticBatch(const double* hOverD, std::size_t n, double* out) const {
  for (std::size_t k = 0; k < n; ++k) out[k] = dynamicMu(rule_, hOverD[k], 0.0);
}

void FrictionLaw::muBatch(const BasalState* s, std::size_t n, double* out) const {
  for (std::size_t k = 0; k < n; ++k) out[k] = mu(s[k]);
}

void FrictionLaw::muStaticBatch(const double* hOverD, std::size_t n, double* out) const {
  for (std::size_t k = 0; k < n; ++k) out[k] = muStatic(hOverD[k]);
}

FrictionBranch PouliquenForterreFriction::branch(const BasalState& s) const {
  if (s.froude >= froudeSwitch_) return FrictionBranch::Dynamic;
  return s.froude > 0.0 ? FrictionBranch::Intermediate : FrictionBranch::Static;
}

std::string PouliquenForterreFriction::describe() const {
  std::ostringstream s;
  s << describeRule("pouliquen_forterre", rule_) << " tan(theta3)-tan(theta1)=" << rule_.startOffset()
    << " kappa=" << kappa_;
  return s.str();
}

std::unique_ptr<FrictionLaw> makeFrictionLaw(const FrictionLawSpec& spec,
                                             const Calibration& calibration) {
  switch (spec.kind) {
    case FrictionLawKind::Coulomb: return std::make_unique<CoulombFriction>(spec.mu);
    case FrictionLawKind::Voellmy:
      return std::make_unique<VoellmyFriction>(spec.mu, spec.xi, spec.gravity);
    case FrictionLawKind::Eq7:
      return std::make_unique<FlowRuleFriction>(calibration.at(spec.AR, spec.flowRule));
    case FrictionLawKind::PouliquenForterre:
      return std::make_unique<PouliquenForterreFriction>(calibration.at(spec.AR, spec.flowRule),
                                                         spec.kappa);
  }
  throw FlowruleError("unknown friction law kind");
}

}  // namespace granflow::flowrule
