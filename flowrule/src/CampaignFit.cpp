#include "granflow/flowrule/CampaignFit.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "granflow/flowrule/Error.hpp"

namespace granflow::flowrule {

CampaignFit fitCampaign(const std::vector<SteadyPoint>& steady, const std::vector<HstopPoint>& hstop,
                        bool withGamma, const std::string& source) {
  std::vector<double> ars;
  auto known = [&](double ar) {
    return std::any_of(ars.begin(), ars.end(), [&](double a) { return std::fabs(a - ar) < 1e-9; });
  };
  for (const auto& p : steady) if (!known(p.AR)) ars.push_back(p.AR);
  for (const auto& p : hstop) if (!known(p.AR)) ars.push_back(p.AR);
  std::sort(ars.begin(), ars.end());

  CampaignFit result;
  std::vector<CalibrationRow> rows;
  for (double ar : ars) {
    ArFit f;
    f.AR = ar;
    for (const auto& p : steady) if (std::fabs(p.AR - ar) < 1e-9) f.steadyPoints.push_back(p);
    for (const auto& p : hstop) if (std::fabs(p.AR - ar) < 1e-9) f.hstopPoints.push_back(p);
    std::ostringstream where;
    where << "AR " << ar << ": ";
    if (f.hstopPoints.empty())
      throw FlowruleError(where.str() + "has steady-flow rows but no h_stop rows to fit Eq. 1");
    if (f.steadyPoints.empty())
      throw FlowruleError(where.str() + "has h_stop rows but no steady-flow rows to fit Eq. 2");
    try {
      f.hstop = HstopCurve::fit(f.hstopPoints);
      std::vector<SteadyPoint> inside;
      for (const auto& p : f.steadyPoints) {
        const double hs = f.hstop.curve.hstop(p.thetaDeg);
        if (std::isfinite(hs) && hs > 0.0) {
          inside.push_back(p);
          continue;
        }
        std::ostringstream why;
        why << "the steady row at theta = " << p.thetaDeg << " deg, H = " << p.H << " d is left out of the Froude fit: it lies ";
        if (std::isfinite(hs))
          why << "at or above theta2 = " << f.hstop.curve.theta2Deg() << " deg of the fitted h_stop curve, where h_stop is 0";
        else
          why << "at or below theta1 = " << f.hstop.curve.theta1Deg() << " deg of the fitted h_stop curve, where h_stop is infinite";
        f.exclusions.push_back(why.str());
        f.excludedSteady.push_back(p);
      }
      f.steadyPoints = std::move(inside);
      f.froude = FroudeLaw::fit(f.steadyPoints, f.hstop.curve, withGamma);
      f.pjfr = PjfrLaw::fit(f.steadyPoints, f.hstop.curve);
    } catch (const FlowruleError& e) {
      std::string left;
      for (const auto& x : f.exclusions) left += "; " + x;
      throw FlowruleError(where.str() + e.what() + left);
    }
    CalibrationRow row;
    row.AR = ar;
    row.theta1Deg = f.hstop.parameters[0].value;
    row.theta1Err = f.hstop.parameters[0].stdError;
    row.theta2Deg = f.hstop.parameters[1].value;
    row.theta2Err = f.hstop.parameters[1].stdError;
    row.A = f.hstop.parameters[2].value;
    row.AErr = f.hstop.parameters[2].stdError;
    row.hstopCovariance = f.hstop.curve.covariance();
    row.beta = f.froude.law.beta();
    row.betaErr = f.froude.parameters[0].stdError;
    if (withGamma) {
      row.gamma = f.froude.law.gamma();
      row.gammaErr = f.froude.parameters[1].stdError;
    }
    rows.push_back(row);
    result.perAR.push_back(std::move(f));
  }
  if (rows.empty()) throw FlowruleError("campaign has no data rows");
  if (rows.size() >= 5) {
    std::vector<double> ar, beta;
    for (const auto& r : rows) { ar.push_back(r.AR); beta.push_back(r.beta); }
    result.sigmoid = BetaSigmoid::fit(ar, beta);
  }
  result.calibration.emplace(rows, result.sigmoid ? std::optional<BetaSigmoid>(result.sigmoid->sigmoid)
                                                  : std::nullopt,
                             source);
  return result;
}

}  // namespace granflow::flowrule
