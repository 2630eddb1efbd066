#pragma once
// The improved Pouliquen-Jenkins flow rule of paper Appendix D, Eq. 9 (Borzsonyi & Ecke 2007):
//   Fr = beta_PJFR * h tan^2(theta) / (h_stop(theta) tan^2(theta1)).
#include "granflow/flowrule/FroudeLaw.hpp"
#include "granflow/flowrule/HstopCurve.hpp"

namespace granflow::flowrule {

class PjfrLaw {
 public:
  PjfrLaw() = default;
  PjfrLaw(double betaPjfr, double variance, const HstopCurve& hstop);

  double betaPjfr() const { return beta_; }
  double betaStdError() const;
  /// The abscissa of Eq. 9 for a flow of thickness h (d) at theta (deg).
  double scaledThickness(double h, double thetaDeg) const;
  double froude(double h, double thetaDeg) const { return beta_ * scaledThickness(h, thetaDeg); }
  /// Standard error of the predicted Fr from beta_PJFR alone.
  double froudeStdError(double h, double thetaDeg) const;

  /// Fits beta_PJFR through the origin. Same rules and errors as FroudeLaw::fit.
  static LineFit fit(const std::vector<SteadyPoint>& points, const HstopCurve& hstop);

 private:
  double beta_ = 0.0, variance_ = 0.0;
  HstopCurve hstop_;
};

}  // namespace granflow::flowrule
