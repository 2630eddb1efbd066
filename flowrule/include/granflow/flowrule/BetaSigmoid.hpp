#pragma once
// The beta(AR) sigmoid of paper Eq. 4:  beta = A2 + (A1 - A2) / (1 + (AR/A0)^p).
// A1 is the low-AR plateau, A2 the high-AR one, A0 the AR of the mid-point, p the steepness.
#include <Eigen/Dense>
#include <vector>

#include "granflow/flowrule/LeastSquares.hpp"

namespace granflow::flowrule {

struct SigmoidFit;

class BetaSigmoid {
 public:
  BetaSigmoid() = default;
  /// Covariance of (A0, A1, A2, p). Throws FlowruleError unless A0 > 0 and p > 0.
  BetaSigmoid(double A0, double A1, double A2, double p,
              const Eigen::Matrix4d& covariance = Eigen::Matrix4d::Zero());

  double A0() const { return A0_; }
  double A1() const { return A1_; }
  double A2() const { return A2_; }
  double p() const { return p_; }
  const Eigen::Matrix4d& covariance() const { return covariance_; }

  double beta(double AR) const;
  /// d beta / d (A0, A1, A2, p) at AR.
  Eigen::Vector4d gradient(double AR) const;
  double betaStdError(double AR) const;

  /// Least-squares fit to (AR, beta) pairs (weighted by 1/sigma^2 when every sigma > 0),
  /// from several automatic starts. Throws FlowruleError for fewer than 5 points.
  static SigmoidFit fit(const std::vector<double>& AR, const std::vector<double>& beta,
                        const std::vector<double>& sigma = {});

 private:
  double A0_ = 1.46, A1_ = 0.22, A2_ = 0.53, p_ = 17.83;
  Eigen::Matrix4d covariance_ = Eigen::Matrix4d::Zero();
};

struct SigmoidFit {
  BetaSigmoid sigmoid;
  LeastSquaresResult leastSquares;
  std::vector<ParameterEstimate> parameters;
  bool weighted = false;
};

}  // namespace granflow::flowrule
