#pragma once
// From a DEM campaign (steady flows and stopping points for several AR) to a Calibration:
// per AR an Eq. 1 fit of the stopping points, an Eq. 2 fit (and Eq. 9) of the steady flows
// against that curve, then the Eq. 4 sigmoid across AR where there are >= 5 of them.
#include <optional>
#include <string>
#include <vector>

#include "granflow/flowrule/BetaSigmoid.hpp"
#include "granflow/flowrule/Calibration.hpp"
#include "granflow/flowrule/FroudeLaw.hpp"
#include "granflow/flowrule/HstopCurve.hpp"
#include "granflow/flowrule/PjfrLaw.hpp"

namespace granflow::flowrule {

struct ArFit {
  double AR = 1.0;
  std::vector<HstopPoint> hstopPoints;
  std::vector<SteadyPoint> steadyPoints;  ///< those fitted: inside (theta1, theta2) of the fitted h_stop curve
  /// Steady rows outside (theta1, theta2) of the fitted h_stop curve, where h / h_stop is not
  /// finite (a steady flow the curve says cannot exist: the fitted theta1 or theta2 is off, or
  /// the row did not reach steady flow), left out of Eq. 2 and named in `exclusions`.
  std::vector<SteadyPoint> excludedSteady;
  std::vector<std::string> exclusions;
  HstopFit hstop;
  LineFit froude;
  LineFit pjfr;
};

struct CampaignFit {
  std::vector<ArFit> perAR;
  std::optional<SigmoidFit> sigmoid;   ///< unweighted, as the paper fits Eq. 4
  std::optional<Calibration> calibration;
};

/// Groups points by AR (equal within 1e-9) and fits. Throws FlowruleError, naming the AR,
/// when an AR has steady rows but no stopping points (or the reverse) or too few to fit.
/// `source` names where the points came from (the calibration's source text).
CampaignFit fitCampaign(const std::vector<SteadyPoint>& steady,
                        const std::vector<HstopPoint>& hstop, bool withGamma,
                        const std::string& source = "fit of a DEM campaign");

}  // namespace granflow::flowrule
