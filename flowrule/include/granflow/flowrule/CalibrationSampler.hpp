#pragma once
// Monte Carlo over a calibration's uncertainty.
//
// Rows with a fitted (theta1, theta2, A) covariance are sampled from it. Rows with only
// marginal errors (the paper's Table 2) get a reconstructed covariance: the correlations are
// those of an Eq. 1 fit (residuals in theta) to points on the published curve at the
// stopping-point design H = 2, 4, 6, 8, 10, 15, 20, 25, 30, 35, 40 d, i.e. of the Fisher
// matrix J^T J at the published parameters, and the standard deviations are the published
// marginals: C = D R D. Sampling theta2 and A independently instead ignores their strong
// anti-correlation (about -0.99) and inflates the spread of mu_b several times.
// The beta sigmoid is sampled from its 4 x 4 covariance; row betas from their errors.
#include <random>
#include <vector>

#include "granflow/flowrule/Calibration.hpp"

namespace granflow::flowrule {

/// The stopping-point design used to reconstruct covariances (d).
const std::vector<double>& reconstructionDesign();

/// Correlations of an Eq. 1 fit at `row`'s parameters over `design`, scaled to the row's
/// marginal errors.
Eigen::Matrix3d reconstructHstopCovariance(const CalibrationRow& row,
                                           const std::vector<double>& design = reconstructionDesign());

class CalibrationSampler {
 public:
  explicit CalibrationSampler(const Calibration& calibration);
  /// One draw: every row and the sigmoid perturbed; draws that break a constraint
  /// (theta1 < theta2 < 90, A > 0, beta > 0) are redrawn.
  Calibration draw(std::mt19937_64& rng) const;
  const Eigen::Matrix3d& rowCovariance(std::size_t row) const { return covariances_[row]; }

 private:
  const Calibration& calibration_;
  std::vector<Eigen::Matrix3d> covariances_;
  std::vector<Eigen::Matrix3d> factors_;  // Cholesky factors (lower)
  Eigen::Matrix4d sigmoidFactor_ = Eigen::Matrix4d::Zero();
};

}  // namespace granflow::flowrule
