#include "granflow/flowrule/LeastSquares.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "granflow/flowrule/Error.hpp"

namespace granflow::flowrule {

void numericalJacobian(const LeastSquaresProblem& problem, const Eigen::VectorXd& p,
                       Eigen::MatrixXd& jacobian) {
  jacobian.resize(problem.residualCount, problem.parameterCount);
  Eigen::VectorXd rPlus(problem.residualCount), rMinus(problem.residualCount);
  Eigen::VectorXd q = p;
  for (int j = 0; j < problem.parameterCount; ++j) {
    const double step = 1e-6 * std::max(1.0, std::fabs(p[j]));
    q[j] = p[j] + step;
    problem.residuals(q, rPlus);
    q[j] = p[j] - step;
    problem.residuals(q, rMinus);
    q[j] = p[j];
    jacobian.col(j) = (rPlus - rMinus) / (2.0 * step);
  }
}

Eigen::MatrixXd residualScaledCovariance(const Eigen::MatrixXd& jacobian, double residualVariance,
                                         Eigen::VectorXd* singularValues) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian, Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  const Eigen::MatrixXd& v = svd.matrixV();
  const auto np = jacobian.cols();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(np, np);
  const double sMax = s.size() > 0 ? s[0] : 0.0;
  for (Eigen::Index k = 0; k < s.size(); ++k) {
    if (s[k] > 1e-10 * sMax && s[k] > 0.0) {
      cov += (residualVariance / (s[k] * s[k])) * v.col(k) * v.col(k).transpose();
    } else {
      // An unidentifiable direction: every parameter with weight in it has unbounded variance.
      for (Eigen::Index i = 0; i < np; ++i)
        if (std::fabs(v(i, k)) > 1e-6) {
          cov.row(i).setConstant(std::numeric_limits<double>::infinity());
          cov.col(i).setConstant(std::numeric_limits<double>::infinity());
        }
    }
  }
  if (singularValues) *singularValues = s;
  return cov;
}

LeastSquaresResult levenbergMarquardt(const LeastSquaresProblem& problem,
                                      const Eigen::VectorXd& start,
                                      const LeastSquaresOptions& options) {
  const int n = problem.residualCount;
  const int np = problem.parameterCount;
  if (n <= np)
    throw FlowruleError("least squares: " + std::to_string(n) + " data points cannot fit " +
                        std::to_string(np) + " parameters (need at least " +
                        std::to_string(np + 1) + ")");
  auto jacobianAt = [&](const Eigen::VectorXd& p, Eigen::MatrixXd& jac) {
    if (problem.jacobian) problem.jacobian(p, jac); else numericalJacobian(problem, p, jac);
  };

  Eigen::VectorXd p = start;
  Eigen::VectorXd r(n);
  problem.residuals(p, r);
  if (!r.allFinite()) throw FlowruleError("least squares: residuals are not finite at the start");
  double chi2 = r.squaredNorm();
  double lambda = options.initialLambda;
  Eigen::MatrixXd jac(n, np);
  LeastSquaresResult result;
  Eigen::VectorXd trial(np), rTrial(n);

  int iteration = 0;
  bool converged = false;
  jacobianAt(p, jac);
  for (; iteration < options.maxIterations && !converged; ++iteration) {
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd gradient = jac.transpose() * r;
    if (gradient.lpNorm<Eigen::Infinity>() <= 1e-300) { converged = true; break; }
    bool accepted = false;
    while (!accepted) {
      Eigen::MatrixXd a = jtj;
      for (int j = 0; j < np; ++j) a(j, j) += lambda * std::max(jtj(j, j), 1e-12);
      const Eigen::VectorXd step = a.ldlt().solve(-gradient);
      trial = p + step;
      problem.residuals(trial, rTrial);
      const double chi2Trial = rTrial.allFinite() ? rTrial.squaredNorm()
                                                  : std::numeric_limits<double>::infinity();
      if (chi2Trial <= chi2) {
        const double decrease = chi2 - chi2Trial;
        const double stepSize = step.norm() / (p.norm() + 1e-12);
        p = trial;
        r = rTrial;
        chi2 = chi2Trial;
        lambda = std::max(lambda / 10.0, 1e-15);
        accepted = true;
        if (decrease <= options.relativeTolerance * (chi2 + 1e-300) &&
            stepSize <= 1e-8)
          converged = true;
        jacobianAt(p, jac);
      } else {
        lambda *= 10.0;
        if (lambda > 1e16) {  // no downhill step exists at round-off: a minimum
          converged = true;
          break;
        }
      }
    }
  }

  result.parameters = p;
  result.chi2 = chi2;
  result.dof = n - np;
  result.iterations = iteration;
  result.converged = converged;
  result.covariance = residualScaledCovariance(jac, result.residualVariance(), &result.singularValues);
  return result;
}

}  // namespace granflow::flowrule
