#include "granflow/flowrule/PjfrLaw.hpp"

#include <cmath>
#include <numbers>

#include "granflow/flowrule/Error.hpp"

namespace granflow::flowrule {

PjfrLaw::PjfrLaw(double betaPjfr, double variance, const HstopCurve& hstop)
    : beta_(betaPjfr), variance_(variance), hstop_(hstop) {}

double PjfrLaw::betaStdError() const { return std::sqrt(variance_); }

double PjfrLaw::scaledThickness(double h, double thetaDeg) const {
  const double t = std::tan(thetaDeg * std::numbers::pi / 180.0);
  const double t1 = hstop_.tanTheta1();
  return h * t * t / (hstop_.hstop(thetaDeg) * t1 * t1);
}

double PjfrLaw::froudeStdError(double h, double thetaDeg) const {
  return std::sqrt(variance_) * scaledThickness(h, thetaDeg);
}

LineFit PjfrLaw::fit(const std::vector<SteadyPoint>& points, const HstopCurve& hstop) {
  std::vector<double> x, y, s;
  const PjfrLaw shape(1.0, 0.0, hstop);
  for (const auto& pt : points) {
    const double hs = hstop.hstop(pt.thetaDeg);
    if (!std::isfinite(hs) || !(hs > 0.0))
      throw FlowruleError("PJFR fit: theta = " + std::to_string(pt.thetaDeg) +
                          " deg lies outside (theta1, theta2) of the h_stop curve");
    x.push_back(shape.scaledThickness(pt.h, pt.thetaDeg));
    y.push_back(pt.froude());
    s.push_back(pt.froudeError());
  }
  return fitLine(x, y, s, false, "beta_PJFR", "");
}

}  // namespace granflow::flowrule
