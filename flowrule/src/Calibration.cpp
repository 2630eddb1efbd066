#include "granflow/flowrule/Calibration.hpp"
#include "granflow/flowrule/CalibrationSampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "granflow/flowrule/Error.hpp"

namespace granflow::flowrule {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

std::string arText(double AR) {
  std::ostringstream s;
  s << AR;
  return s.str();
}
}  // namespace

HstopCurve CalibrationRow::curve() const {
  // Without a fitted covariance (a published table's marginal errors), the correlations of an
  // Eq. 1 fit at these parameters: a diagonal one would ignore that theta2 and A move together
  // (about -0.98), and the curve's error bands would be far too wide (docs/physics.md §3).
  return HstopCurve(theta1Deg, theta2Deg, A, hstopCovariance ? *hstopCovariance : reconstructHstopCovariance(*this));
}

LocalFlowRule::LocalFlowRule(double AR, double weight, const HstopCurve& lower,
                             const HstopCurve& upper, double startOffsetLower,
                             double startOffsetUpper, double beta, double gamma)
    : AR_(AR), w_(weight), beta_(beta), gamma_(gamma) {
  // mu_stop,k(h) = t1 + (t2 - t1) A/(A + h)
  c1_ = (1.0 - w_) * lower.tanTheta1() + w_ * upper.tanTheta1();
  Aa_ = lower.A();
  Ab_ = upper.A();
  Pa_ = (1.0 - w_) * (lower.tanTheta2() - lower.tanTheta1()) * lower.A();
  Pb_ = w_ * (upper.tanTheta2() - upper.tanTheta1()) * upper.A();
  startOffset_ = (1.0 - w_) * startOffsetLower + w_ * startOffsetUpper;
}

double LocalFlowRule::hstop(double thetaDeg) const {
  const double T = std::tan(thetaDeg * kDeg);
  if (T <= tanTheta1()) return std::numeric_limits<double>::infinity();
  if (T >= tanTheta2()) return 0.0;
  // c1 - T + Pa/(Aa+h) + Pb/(Ab+h) = 0, times (Aa+h)(Ab+h): a h^2 + b h + c = 0 with a < 0.
  const double k = c1_ - T;
  const double a = k;
  const double b = k * (Aa_ + Ab_) + Pa_ + Pb_;
  const double c = k * Aa_ * Ab_ + Pa_ * Ab_ + Pb_ * Aa_;
  // The positive root (c > 0 since mu_stop(0) > T, a < 0): stable form.
  const double disc = std::sqrt(std::max(0.0, b * b - 4.0 * a * c));
  const double q = -0.5 * (b + std::copysign(disc, b));
  double h = q / a;
  if (!(h > 0.0)) h = c / q;
  // One Newton step polishes round-off from the quadratic.
  const double f = muStop(h) - T;
  const double df = -Pa_ / ((Aa_ + h) * (Aa_ + h)) - Pb_ / ((Ab_ + h) * (Ab_ + h));
  if (df < 0.0) h -= f / df;
  return h;
}

Calibration::Calibration(std::vector<CalibrationRow> rows, std::optional<BetaSigmoid> sigmoid,
                         std::string source)
    : rows_(std::move(rows)), sigmoid_(std::move(sigmoid)), source_(std::move(source)) {
  if (rows_.empty()) throw FlowruleError("calibration '" + source_ + "' has no rows");
  std::sort(rows_.begin(), rows_.end(),
            [](const CalibrationRow& a, const CalibrationRow& b) { return a.AR < b.AR; });
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    const auto& r = rows_[i];
    if (!(r.AR >= 1.0) || !std::isfinite(r.AR))
      throw FlowruleError("calibration '" + source_ + "': AR must be >= 1 (got " + arText(r.AR) + ")");
    if (i > 0 && r.AR - rows_[i - 1].AR < 1e-9)
      throw FlowruleError("calibration '" + source_ + "': AR " + arText(r.AR) + " appears twice");
    try {
      (void)r.curve();
    } catch (const FlowruleError& e) {
      throw FlowruleError("calibration '" + source_ + "', AR " + arText(r.AR) + ": " + e.what());
    }
    if (!(r.beta > 0.0) || !std::isfinite(r.beta))
      throw FlowruleError("calibration '" + source_ + "', AR " + arText(r.AR) + ": beta must be > 0");
    if (r.theta3Deg && !(*r.theta3Deg >= r.theta1Deg && *r.theta3Deg < 90.0))
      throw FlowruleError("calibration '" + source_ + "', AR " + arText(r.AR) +
                          ": theta3 must lie in [theta1, 90) degrees");
  }
}

Calibration Calibration::withRefittedSigmoid(std::vector<CalibrationRow> rows, std::string source) {
  std::optional<BetaSigmoid> sigmoid;
  if (rows.size() >= 5) {
    std::vector<double> ar, beta;
    for (const auto& r : rows) {
      ar.push_back(r.AR);
      beta.push_back(r.beta);
    }
    sigmoid = BetaSigmoid::fit(ar, beta).sigmoid;
  }
  return Calibration(std::move(rows), std::move(sigmoid), std::move(source));
}

double Calibration::beta(double AR, BetaSource source) const {
  const bool useSigmoid = source == BetaSource::Sigmoid ||
                          (source == BetaSource::Auto && sigmoid_.has_value());
  if (useSigmoid) {
    if (!sigmoid_)
      throw FlowruleError("calibration '" + source_ + "' has no beta sigmoid (needs >= 5 AR rows)");
    return sigmoid_->beta(AR);
  }
  if (AR <= arMin()) return rows_.front().beta;
  if (AR >= arMax()) return rows_.back().beta;
  const auto up = std::upper_bound(rows_.begin(), rows_.end(), AR,
                                   [](double a, const CalibrationRow& r) { return a < r.AR; });
  const auto lo = up - 1;
  const double w = (AR - lo->AR) / (up->AR - lo->AR);
  return (1.0 - w) * lo->beta + w * up->beta;
}

LocalFlowRule Calibration::at(double AR, const FlowRuleOptions& options) const {
  if (!std::isfinite(AR))
    throw FlowruleError("calibration '" + source_ + "': AR is not finite");
  const double tol = 1e-12;
  if ((AR < arMin() - tol || AR > arMax() + tol) && !options.extrapolate) {
    std::ostringstream s;
    s << "AR = " << AR << " lies outside the calibrated range [" << arMin() << ", " << arMax()
      << "] of '" << source_ << "' (ask for extrapolation to hold the end row)";
    throw FlowruleError(s.str());
  }
  if (!(options.theta3OffsetDeg >= 0.0 && options.theta3OffsetDeg < 20.0))
    throw FlowruleError("theta3 offset must be in [0, 20) degrees");
  std::size_t lo = 0, hi = 0;
  double w = 0.0;
  if (AR <= arMin()) {
    lo = hi = 0;
  } else if (AR >= arMax()) {
    lo = hi = rows_.size() - 1;
  } else {
    hi = static_cast<std::size_t>(
        std::upper_bound(rows_.begin(), rows_.end(), AR,
                         [](double a, const CalibrationRow& r) { return a < r.AR; }) -
        rows_.begin());
    lo = hi - 1;
    w = (AR - rows_[lo].AR) / (rows_[hi].AR - rows_[lo].AR);
  }
  auto startOffset = [&](const CalibrationRow& r) {
    const double t1 = std::tan(r.theta1Deg * kDeg);
    const double t3 = r.theta3Deg ? std::tan(*r.theta3Deg * kDeg)
                                  : std::tan((r.theta1Deg + options.theta3OffsetDeg) * kDeg);
    return t3 - t1;
  };
  const auto& a = rows_[lo];
  const auto& b = rows_[hi];
  double beta = 0.0;
  if (options.betaSource == BetaSource::Rows ||
      (options.betaSource == BetaSource::Auto && !sigmoid_))
    beta = (1.0 - w) * a.beta + w * b.beta;
  else
    beta = this->beta(AR, BetaSource::Sigmoid);
  if (options.betaOverride) {
    if (!(*options.betaOverride > 0.0)) throw FlowruleError("beta override must be > 0");
    beta = *options.betaOverride;
  }
  const double gamma = options.gammaOverride ? *options.gammaOverride
                                             : (1.0 - w) * a.gamma + w * b.gamma;
  return LocalFlowRule(AR, w, a.curve(), b.curve(), startOffset(a), startOffset(b), beta, gamma);
}

BetaSigmoid publishedSigmoid() { return BetaSigmoid(1.46, 0.22, 0.53, 17.83); }

const Calibration& embeddedCalibration() {
  // Paper Table 2 (Liu, Jing, Pahtz, Cui, Zhou & Fu), copied from
  // ../shared/reference/table2_fit_parameters.csv: AR, theta1, err, theta2, err, A, err, beta, err.
  static const Calibration calibration = [] {
    const double table[][9] = {
        {1.0, 19.40, 0.04, 37.68, 3.06, 1.65, 0.41, 0.219, 0.002},
        {1.1, 20.60, 0.04, 43.74, 6.41, 0.95, 0.40, 0.231, 0.002},
        {1.2, 22.34, 0.07, 38.39, 5.93, 1.51, 0.84, 0.233, 0.005},
        {1.3, 24.20, 0.03, 39.92, 3.46, 1.43, 0.45, 0.240, 0.001},
        {1.4, 25.70, 0.07, 44.71, 8.18, 1.09, 0.53, 0.336, 0.001},
        {1.5, 26.20, 0.04, 40.80, 0.96, 2.71, 0.29, 0.411, 0.001},
        {2.0, 27.30, 0.03, 44.77, 1.60, 1.96, 0.29, 0.516, 0.001},
        {2.5, 28.28, 0.02, 60.99, 8.16, 0.44, 0.23, 0.532, 0.003},
        {3.0, 28.86, 0.04, 53.48, 7.61, 0.68, 0.36, 0.541, 0.002},
    };
    std::vector<CalibrationRow> rows;
    for (const auto& t : table) {
      CalibrationRow r;
      r.AR = t[0];
      r.theta1Deg = t[1]; r.theta1Err = t[2];
      r.theta2Deg = t[3]; r.theta2Err = t[4];
      r.A = t[5]; r.AErr = t[6];
      r.beta = t[7]; r.betaErr = t[8];
      rows.push_back(r);
    }
    return Calibration::withRefittedSigmoid(
        std::move(rows), "embedded: Liu et al., Table 2 and Eq. 4 (refitted)");
  }();
  return calibration;
}

}  // namespace granflow::flowrule
