#pragma once
// Levenberg-Marquardt for small nonlinear least-squares problems, with the parameter
// covariance scaled by the residual variance (the "fitting error" the paper quotes).
//
// The caller supplies weighted residuals r_i(p) = (y_i - f(x_i; p)) / sigma_i. The covariance
// is C = s^2 (J^T J)^-1 with s^2 = chi^2 / (n - p): it does not trust the sigmas' absolute
// scale, only their ratios, which is what a fit to simulation data with estimated errors
// needs.
#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

namespace granflow::flowrule {

struct LeastSquaresProblem {
  int parameterCount = 0;
  int residualCount = 0;
  /// r(p): fills the weighted residual vector (size residualCount).
  std::function<void(const Eigen::VectorXd& p, Eigen::VectorXd& r)> residuals;
  /// Optional analytic Jacobian dr/dp (residualCount x parameterCount); central differences
  /// are used when it is empty.
  std::function<void(const Eigen::VectorXd& p, Eigen::MatrixXd& jacobian)> jacobian;
};

struct LeastSquaresOptions {
  int maxIterations = 500;
  double relativeTolerance = 1e-14;  ///< stop when chi^2 and the step stop changing
  double initialLambda = 1e-3;
};

struct LeastSquaresResult {
  Eigen::VectorXd parameters;
  Eigen::MatrixXd covariance;  ///< residual-scaled; rows/columns of unidentifiable directions are inf
  Eigen::VectorXd singularValues;  ///< of the weighted Jacobian at the solution
  double chi2 = 0.0;
  int dof = 0;
  int iterations = 0;
  bool converged = false;
  double residualVariance() const { return dof > 0 ? chi2 / dof : 0.0; }
};

/// Jacobian of r by central differences (used when the problem gives none).
void numericalJacobian(const LeastSquaresProblem& problem, const Eigen::VectorXd& p,
                       Eigen::MatrixXd& jacobian);

/// Minimises sum r_i^2 from `start`. Throws FlowruleError if n <= p or the residuals are not
/// finite at the start.
LeastSquaresResult levenbergMarquardt(const LeastSquaresProblem& problem,
                                      const Eigen::VectorXd& start,
                                      const LeastSquaresOptions& options = {});

/// Residual-scaled covariance s^2 (J^T J)^-1 from a weighted Jacobian, by SVD; directions whose
/// singular value is below 1e-10 of the largest are unidentifiable and give infinite variance
/// to every parameter they involve.
Eigen::MatrixXd residualScaledCovariance(const Eigen::MatrixXd& jacobian, double residualVariance,
                                         Eigen::VectorXd* singularValues = nullptr);

/// One fitted parameter as a report shows it.
struct ParameterEstimate {
  std::string name;
  double value = 0.0;
  double stdError = 0.0;
  bool constrained = true;  ///< false when the data cannot pin it down (see `note`)
  std::string note;
};

}  // namespace granflow::flowrule
