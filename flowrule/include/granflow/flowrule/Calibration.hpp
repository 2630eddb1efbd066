#pragma once
// A flow-rule calibration: per-AR rows of Eq. 1 (theta1, theta2, A), Eq. 2 (beta, gamma) and
// the start angle theta3 of Pouliquen & Forterre (2002), with errors and, where known, full
// covariances; plus the beta(AR) sigmoid of Eq. 4.
//
// Interpolation in AR. Interpolating theta1, theta2 and A independently gives non-physical
// h_stop curves (docs/physics.md §3: h_stop(32 deg) = 6.6d at AR 2.0, 8.1d at 2.2, 6.0d at 2.5).
// Instead the friction curve itself is blended: between rows k and k+1, with
// w = (AR - AR_k)/(AR_{k+1} - AR_k),
//     mu_stop(h; AR) = (1 - w) mu_stop,k(h) + w mu_stop,k+1(h),
// and h_stop(theta; AR) is the h where mu_stop(h; AR) = tan theta. For any fixed theta this
// h_stop is monotone in AR between the rows: where the two row curves cross at h*, mu_stop(h*)
// does not depend on w, so the root can never cross h* and d h_stop / d w keeps one sign.
// The start offset tan theta3 - tan theta1 and gamma are blended linearly the same way; beta
// comes from the sigmoid (>= 5 rows) or is interpolated linearly between rows.
#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "granflow/flowrule/BetaSigmoid.hpp"
#include "granflow/flowrule/HstopCurve.hpp"

namespace granflow::flowrule {

struct CalibrationRow {
  double AR = 1.0;
  double theta1Deg = 0.0, theta1Err = 0.0;
  double theta2Deg = 0.0, theta2Err = 0.0;
  double A = 0.0, AErr = 0.0;
  double beta = 0.0, betaErr = 0.0;
  double gamma = 0.0, gammaErr = 0.0;
  std::optional<double> theta3Deg;     ///< P&F start angle, where measured
  std::optional<double> theta3Err;
  /// Full covariance of (theta1 [deg], theta2 [deg], A) where the fit that made the row is
  /// known; otherwise only the marginal errors above exist.
  std::optional<Eigen::Matrix3d> hstopCovariance;
  /// The row's Eq. 1 curve (covariance: the full one, or the diagonal of the marginals).
  HstopCurve curve() const;
};

enum class BetaSource { Auto, Sigmoid, Rows };

struct FlowRuleOptions {
  BetaSource betaSource = BetaSource::Auto;  ///< Auto: the sigmoid where there is one
  bool extrapolate = false;  ///< outside [AR_min, AR_max]: hold the end row (else an error)
  /// theta3 - theta1 where a row has no theta3 (P&F 2002 glass beads: 22.2 - 21.0 deg).
  double theta3OffsetDeg = 1.2;
  std::optional<double> gammaOverride;  ///< replace every row's gamma
  /// Replace beta (e.g. hold it at another AR's value to separate the effect of beta from
  /// that of theta1, theta2, A).
  std::optional<double> betaOverride;
};

/// The flow rule at one AR: a blend of at most two calibration rows. Cheap to evaluate; the
/// friction laws hold one per material.
class LocalFlowRule {
 public:
  LocalFlowRule() = default;
  LocalFlowRule(double AR, double weight, const HstopCurve& lower, const HstopCurve& upper,
                double startOffsetLower, double startOffsetUpper, double beta, double gamma);

  double AR() const { return AR_; }
  double beta() const { return beta_; }
  double gamma() const { return gamma_; }
  /// tan theta_stop(h) blended (h in d): the Eq. 1 friction of a layer at rest.
  double muStop(double h) const {
    return c1_ + Pa_ / (Aa_ + h) + Pb_ / (Ab_ + h);
  }
  /// mu_start(h) = mu_stop(h) + (tan theta3 - tan theta1) (Pouliquen & Forterre 2002).
  double muStart(double h) const { return muStop(h) + startOffset_; }
  double startOffset() const { return startOffset_; }
  double tanTheta1() const { return c1_; }          ///< limit of mu_stop for h -> inf
  double tanTheta2() const { return c1_ + Pa_ / Aa_ + Pb_ / Ab_; }  ///< mu_stop(0)
  /// The inverse: h_stop(theta) in d; +inf at or below theta1, 0 at or above theta2.
  double hstop(double thetaDeg) const;
  double weight() const { return w_; }

 private:
  double AR_ = 1.0, w_ = 0.0, beta_ = 0.0, gamma_ = 0.0, startOffset_ = 0.0;
  // mu_stop(h) = c1 + Pa/(Aa + h) + Pb/(Ab + h)
  double c1_ = 0.0, Pa_ = 0.0, Aa_ = 1.0, Pb_ = 0.0, Ab_ = 1.0;
};

class Calibration {
 public:
  /// Rows are sorted by AR; throws FlowruleError on an empty table, a repeated AR or a row
  /// that is not a valid Eq. 1 curve (0 < theta1 < theta2 < 90, A > 0, beta > 0).
  Calibration(std::vector<CalibrationRow> rows, std::optional<BetaSigmoid> sigmoid,
              std::string source);
  /// Same, with the sigmoid refitted (unweighted) to the rows' beta where there are >= 5 rows.
  static Calibration withRefittedSigmoid(std::vector<CalibrationRow> rows, std::string source);

  const std::vector<CalibrationRow>& rows() const { return rows_; }
  const std::optional<BetaSigmoid>& sigmoid() const { return sigmoid_; }
  const std::string& source() const { return source_; }
  double arMin() const { return rows_.front().AR; }
  double arMax() const { return rows_.back().AR; }

  /// beta at AR by the chosen source (Auto: the sigmoid if present, else the rows).
  double beta(double AR, BetaSource source = BetaSource::Auto) const;
  /// The flow rule at AR. Throws FlowruleError outside [arMin, arMax] unless extrapolate.
  LocalFlowRule at(double AR, const FlowRuleOptions& options = {}) const;

 private:
  std::vector<CalibrationRow> rows_;
  std::optional<BetaSigmoid> sigmoid_;
  std::string source_;
};

/// The paper's Table 2 with the beta sigmoid refitted to its beta column (the default
/// calibration; source: ../shared/reference/table2_fit_parameters.csv).
const Calibration& embeddedCalibration();
/// Eq. 4 with the paper's published, rounded parameters (A0 1.46, A1 0.22, A2 0.53, p 17.83).
BetaSigmoid publishedSigmoid();

}  // namespace granflow::flowrule
