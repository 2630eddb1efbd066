#include "granflow/flowrule/BetaSigmoid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "granflow/flowrule/Error.hpp"

namespace granflow::flowrule {

BetaSigmoid::BetaSigmoid(double A0, double A1, double A2, double p, const Eigen::Matrix4d& covariance)
    : A0_(A0), A1_(A1), A2_(A2), p_(p), covariance_(covariance) {
  if (!(A0 > 0.0) || !(p > 0.0) || !std::isfinite(A1) || !std::isfinite(A2))
    throw FlowruleError("beta sigmoid: needs A0 > 0, p > 0 and finite A1, A2");
}

double BetaSigmoid::beta(double AR) const {
  return A2_ + (A1_ - A2_) / (1.0 + std::pow(AR / A0_, p_));
}

Eigen::Vector4d BetaSigmoid::gradient(double AR) const {
  const double q = std::pow(AR / A0_, p_);
  const double den = 1.0 + q;
  const double common = -(A1_ - A2_) / (den * den);  // d beta / d q
  return {common * q * (-p_ / A0_), 1.0 / den, 1.0 - 1.0 / den, common * q * std::log(AR / A0_)};
}

double BetaSigmoid::betaStdError(double AR) const {
  const Eigen::Vector4d g = gradient(AR);
  return std::sqrt(g.dot(covariance_ * g));
}

SigmoidFit BetaSigmoid::fit(const std::vector<double>& AR, const std::vector<double>& beta,
                            const std::vector<double>& sigma) {
  const int n = static_cast<int>(AR.size());
  if (n < 5 || beta.size() != AR.size())
    throw FlowruleError("beta sigmoid fit: needs at least 5 (AR, beta) pairs, got " +
                        std::to_string(n));
  for (int i = 0; i < n; ++i)
    if (!(AR[i] > 0.0) || !std::isfinite(beta[i]))
      throw FlowruleError("beta sigmoid fit: AR must be > 0 and beta finite");
  const bool weighted = sigma.size() == AR.size() &&
                        std::all_of(sigma.begin(), sigma.end(), [](double s) { return s > 0.0; });
  LeastSquaresProblem problem;
  problem.parameterCount = 4;
  problem.residualCount = n;
  // Fitted in (ln A0, A1, A2, ln p) so A0, p stay positive.
  auto natural = [](const Eigen::VectorXd& v) {
    return Eigen::Vector4d(std::exp(v[0]), v[1], v[2], std::exp(v[3]));
  };
  problem.residuals = [&](const Eigen::VectorXd& v, Eigen::VectorXd& r) {
    const Eigen::Vector4d q = natural(v);
    for (int i = 0; i < n; ++i) {
      const double model = q[2] + (q[1] - q[2]) / (1.0 + std::pow(AR[i] / q[0], q[3]));
      r[i] = (beta[i] - model) / (weighted ? sigma[i] : 1.0);
    }
  };
  const auto [minIt, maxIt] = std::minmax_element(beta.begin(), beta.end());
  const auto [arMin, arMax] = std::minmax_element(AR.begin(), AR.end());
  LeastSquaresResult best;
  best.chi2 = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= 7; ++k) {
    const double a0 = *arMin + (*arMax - *arMin) * k / 8.0;
    for (double p : {2.0, 5.0, 10.0, 20.0, 40.0}) {
      Eigen::VectorXd start(4);
      start << std::log(a0), *minIt, *maxIt, std::log(p);
      LeastSquaresResult res = levenbergMarquardt(problem, start);
      if (res.chi2 < best.chi2) best = res;
    }
  }
  const Eigen::Vector4d q = natural(best.parameters);
  // Covariance in the natural parameters.
  LeastSquaresProblem nat = problem;
  nat.residuals = [&](const Eigen::VectorXd& w, Eigen::VectorXd& r) {
    for (int i = 0; i < n; ++i) {
      const double model = w[2] + (w[1] - w[2]) / (1.0 + std::pow(AR[i] / w[0], w[3]));
      r[i] = (beta[i] - model) / (weighted ? sigma[i] : 1.0);
    }
  };
  Eigen::MatrixXd jac;
  numericalJacobian(nat, q, jac);
  SigmoidFit fit;
  fit.weighted = weighted;
  fit.leastSquares = best;
  fit.leastSquares.parameters = q;
  fit.leastSquares.covariance =
      residualScaledCovariance(jac, best.residualVariance(), &fit.leastSquares.singularValues);
  const char* names[] = {"A0", "A1", "A2", "p"};
  for (int j = 0; j < 4; ++j) {
    ParameterEstimate e;
    e.name = names[j];
    e.value = q[j];
    e.stdError = std::sqrt(std::max(0.0, fit.leastSquares.covariance(j, j)));
    if (!std::isfinite(e.stdError) || e.stdError >= std::fabs(e.value)) {
      e.constrained = false;
      e.note = std::string(names[j]) + " is not constrained: the AR values do not resolve both plateaus and the step";
    }
    fit.parameters.push_back(e);
  }
  fit.sigmoid = BetaSigmoid(q[0], q[1], q[2], q[3], fit.leastSquares.covariance);
  return fit;
}

}  // namespace granflow::flowrule
