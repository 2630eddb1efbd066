#pragma once
// Pouliquen's flow rule, paper Eq. 2:  Fr = u/sqrt(g h) = beta h/h_stop(theta) - gamma
// (gamma = 0 in the paper; Forterre & Pouliquen 2003 allow an intercept). Fr is u/sqrt(gh)
// exactly as the paper calibrates it: not u/sqrt(g h cos theta).
#include <Eigen/Dense>
#include <vector>

#include "granflow/flowrule/HstopCurve.hpp"
#include "granflow/flowrule/LeastSquares.hpp"

namespace granflow::flowrule {

/// One steady, uniform DEM flow: lengths in d, velocity in sqrt(g d).
struct SteadyPoint {
  double AR = 1.0;
  double thetaDeg = 0.0;
  double H = 0.0;     ///< initial (settled) thickness
  double h = 0.0;     ///< measured flow thickness, 2 sum z_i / n
  double u = 0.0;     ///< mean velocity along the slope
  double hErr = 0.0;  ///< <= 0: unknown
  double uErr = 0.0;  ///< <= 0: unknown
  double froude() const;        ///< u / sqrt(h)  (units: sqrt(g d), d)
  double froudeError() const;   ///< propagated from uErr, hErr; 0 when both are unknown
};

struct LineFit;

class FroudeLaw {
 public:
  FroudeLaw() = default;
  /// Covariance of (beta, gamma); for a fit without intercept only (0,0) is used.
  FroudeLaw(double beta, double gamma = 0.0, const Eigen::Matrix2d& covariance = Eigen::Matrix2d::Zero(),
            bool hasGamma = false);

  double beta() const { return beta_; }
  double gamma() const { return gamma_; }
  bool hasGamma() const { return hasGamma_; }
  const Eigen::Matrix2d& covariance() const { return covariance_; }

  /// Fr at x = h / h_stop.
  double froude(double hOverHstop) const { return beta_ * hOverHstop - gamma_; }
  /// Standard error of the predicted Fr at x (parameter uncertainty only).
  double froudeStdError(double hOverHstop) const;

  /// Fits Fr = beta x (or beta x - gamma) to the points, with x = h / h_stop(theta) from the
  /// given curve. Points with known u and h errors are weighted when all have them.
  /// Throws FlowruleError if too few points (< 3 for beta, < 4 with gamma) or a point lies
  /// at or below theta1 (h_stop infinite).
  static LineFit fit(const std::vector<SteadyPoint>& points, const HstopCurve& hstop,
                     bool withGamma);

 private:
  double beta_ = 0.0, gamma_ = 0.0;
  Eigen::Matrix2d covariance_ = Eigen::Matrix2d::Zero();
  bool hasGamma_ = false;
};

/// A weighted straight-line fit y = slope x - intercept with its least-squares record.
struct LineFit {
  FroudeLaw law;  ///< slope = beta, intercept = gamma
  LeastSquaresResult leastSquares;
  std::vector<ParameterEstimate> parameters;
  std::vector<double> x, y;  ///< the abscissae and Froude numbers fitted
  bool weighted = false;
};

/// Straight-line least squares y = slope x - intercept (intercept fixed at 0 unless
/// withIntercept), weights 1/sigma^2 where sigma > 0 for every point.
LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y,
                const std::vector<double>& sigma, bool withIntercept,
                const char* slopeName, const char* interceptName);

}  // namespace granflow::flowrule
