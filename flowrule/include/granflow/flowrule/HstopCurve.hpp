#pragma once
// The h_stop(theta) curve of paper Eq. 1:  h_stop/d = A (tan th2 - tan th)/(tan th - tan th1),
// and its inverse, the stopping angle of a layer of thickness h:
//   tan th_stop(h) = (A tan th2 + h tan th1)/(A + h)          (= mu_stop(h), Pouliquen 1999).
// Angles are in degrees, thicknesses in particle diameters d.
#include <Eigen/Dense>
#include <vector>

#include "granflow/flowrule/LeastSquares.hpp"

namespace granflow::flowrule {

/// One measured stopping point: a layer of thickness H stops below thetaStopDeg.
struct HstopPoint {
  double AR = 1.0;              ///< aspect ratio of the particles
  double H = 0.0;               ///< d
  double thetaStopDeg = 0.0;    ///< degrees
  double thetaStopErr = 0.0;    ///< degrees; <= 0 means unknown (unit weight)
};

struct HstopFit;

class HstopCurve {
 public:
  HstopCurve() = default;
  /// Throws FlowruleError unless 0 < theta1 < theta2 < 90 and A > 0.
  HstopCurve(double theta1Deg, double theta2Deg, double A,
             const Eigen::Matrix3d& covariance = Eigen::Matrix3d::Zero());

  double theta1Deg() const { return theta1Deg_; }
  double theta2Deg() const { return theta2Deg_; }
  double A() const { return A_; }
  double tanTheta1() const { return tan1_; }
  double tanTheta2() const { return tan2_; }
  /// Covariance of (theta1 [deg], theta2 [deg], A).
  const Eigen::Matrix3d& covariance() const { return covariance_; }

  /// Eq. 1: h_stop/d; +inf for theta <= theta1, 0 for theta >= theta2.
  double hstop(double thetaDeg) const;
  /// Inverse of Eq. 1: the stopping angle (degrees) of a layer of thickness h (d).
  double thetaStopDeg(double h) const;
  /// tan theta_stop(h): the friction coefficient that holds a layer of thickness h at rest
  /// in steady state. Decreases from tan th2 (h = 0) to tan th1 (h -> inf).
  double muStop(double h) const { return (A_ * tan2_ + h * tan1_) / (A_ + h); }

  /// Standard error of h_stop(theta) from the parameter covariance (delta method).
  double hstopStdError(double thetaDeg) const;
  /// Standard error of theta_stop(h), degrees.
  double thetaStopStdErrorDeg(double h) const;

  /// Fits Eq. 1 to stopping points by Levenberg-Marquardt with residuals in theta. Starting
  /// values come from a coarse scan of the admissible region, the fit keeps
  /// theta1 < every theta_stop < theta2 < 90 and A > 0, and parameters the data cannot
  /// constrain are flagged. Throws FlowruleError for fewer than 4 points or bad values.
  static HstopFit fit(const std::vector<HstopPoint>& points);

 private:
  double theta1Deg_ = 20.0, theta2Deg_ = 30.0, A_ = 1.0;
  double tan1_ = 0.0, tan2_ = 0.0;
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Zero();
};

struct HstopFit {
  HstopCurve curve;
  LeastSquaresResult leastSquares;         ///< in (theta1, theta2, A)
  std::vector<ParameterEstimate> parameters;  ///< theta1, theta2, A with flags
  bool weighted = false;                   ///< true when every point had an error
  /// True when every parameter is constrained by the data.
  bool wellConstrained() const;
};

}  // namespace granflow::flowrule
