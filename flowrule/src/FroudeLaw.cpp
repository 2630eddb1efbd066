#include "granflow/flowrule/FroudeLaw.hpp"

#include <algorithm>
#include <cmath>

#include "granflow/flowrule/Error.hpp"

namespace granflow::flowrule {

double SteadyPoint::froude() const { return u / std::sqrt(h); }

double SteadyPoint::froudeError() const {
  // Fr = u h^-1/2: dFr = dU/sqrt(h) (+) u dh / (2 h^3/2)
  const double a = uErr > 0.0 ? uErr / std::sqrt(h) : 0.0;
  const double b = hErr > 0.0 ? 0.5 * u * hErr / (h * std::sqrt(h)) : 0.0;
  return std::hypot(a, b);
}

FroudeLaw::FroudeLaw(double beta, double gamma, const Eigen::Matrix2d& covariance, bool hasGamma)
    : beta_(beta), gamma_(gamma), covariance_(covariance), hasGamma_(hasGamma) {
  if (!std::isfinite(beta) || !(beta > 0.0))
    throw FlowruleError("Froude law: beta must be > 0 (got " + std::to_string(beta) + ")");
  if (!std::isfinite(gamma)) throw FlowruleError("Froude law: gamma must be finite");
}

double FroudeLaw::froudeStdError(double x) const {
  const Eigen::Vector2d g(x, hasGamma_ ? -1.0 : 0.0);
  return std::sqrt(g.dot(covariance_ * g));
}

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y,
                const std::vector<double>& sigma, bool withIntercept, const char* slopeName,
                const char* interceptName) {
  const int n = static_cast<int>(x.size());
  const int np = withIntercept ? 2 : 1;
  if (n < np + 2)
    throw FlowruleError(std::string("line fit of ") + slopeName + ": " + std::to_string(n) +
                        " points are too few (need at least " + std::to_string(np + 2) + ")");
  const bool weighted =
      !sigma.empty() && std::all_of(sigma.begin(), sigma.end(), [](double s) { return s > 0.0; });
  LeastSquaresProblem problem;
  problem.parameterCount = np;
  problem.residualCount = n;
  problem.residuals = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
    for (int i = 0; i < n; ++i) {
      const double model = p[0] * x[i] - (withIntercept ? p[1] : 0.0);
      r[i] = (y[i] - model) / (weighted ? sigma[i] : 1.0);
    }
  };
  problem.jacobian = [&](const Eigen::VectorXd&, Eigen::MatrixXd& j) {
    j.resize(n, np);
    for (int i = 0; i < n; ++i) {
      const double w = weighted ? sigma[i] : 1.0;
      j(i, 0) = -x[i] / w;
      if (withIntercept) j(i, 1) = 1.0 / w;
    }
  };
  // Start from the ratio estimate: linear problems converge in one LM step.
  double sxy = 0.0, sxx = 0.0;
  for (int i = 0; i < n; ++i) { sxy += x[i] * y[i]; sxx += x[i] * x[i]; }
  Eigen::VectorXd start(np);
  start[0] = sxx > 0.0 ? sxy / sxx : 0.0;
  if (withIntercept) start[1] = 0.0;

  LineFit fit;
  fit.leastSquares = levenbergMarquardt(problem, start);
  fit.weighted = weighted;
  fit.x = x;
  fit.y = y;
  const Eigen::VectorXd& p = fit.leastSquares.parameters;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  cov.topLeftCorner(np, np) = fit.leastSquares.covariance;
  for (int j = 0; j < np; ++j) {
    ParameterEstimate e;
    e.name = j == 0 ? slopeName : interceptName;
    e.value = p[j];
    e.stdError = std::sqrt(std::max(0.0, cov(j, j)));
    if (!std::isfinite(e.stdError)) {
      e.constrained = false;
      e.note = e.name + " is not identifiable (all abscissae equal?)";
    }
    fit.parameters.push_back(e);
  }
  if (!(p[0] > 0.0))
    throw FlowruleError(std::string("line fit: fitted ") + slopeName + " = " +
                        std::to_string(p[0]) + " is not positive: Fr does not grow with h/h_stop");
  fit.law = FroudeLaw(p[0], withIntercept ? p[1] : 0.0, cov, withIntercept);
  return fit;
}

LineFit FroudeLaw::fit(const std::vector<SteadyPoint>& points, const HstopCurve& hstop,
                       bool withGamma) {
  std::vector<double> x, y, s;
  for (const auto& pt : points) {
    const double hs = hstop.hstop(pt.thetaDeg);
    if (!std::isfinite(hs))
      throw FlowruleError("Froude fit: a steady flow at theta = " + std::to_string(pt.thetaDeg) +
                          " deg lies at or below theta1 = " + std::to_string(hstop.theta1Deg()) +
                          " deg, where h_stop is infinite");
    if (!(hs > 0.0))
      throw FlowruleError("Froude fit: theta = " + std::to_string(pt.thetaDeg) +
                          " deg is at or above theta2, where h_stop = 0");
    x.push_back(pt.h / hs);
    y.push_back(pt.froude());
    s.push_back(pt.froudeError());
  }
  return fitLine(x, y, s, withGamma, "beta", "gamma");
}

}  // namespace granflow::flowrule
