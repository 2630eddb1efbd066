#include "granflow/flowrule/HstopCurve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "granflow/flowrule/Error.hpp"

namespace granflow::flowrule {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }
double logit(double y) { return std::log(y / (1.0 - y)); }

// The fit runs in unconstrained variables (a, b, c):
//   theta1 = thetaMin * s(a),  theta2 = thetaMax + (90 - thetaMax) * s(b),  A = exp(c),
// so every trial keeps 0 < theta1 < min theta_stop <= max theta_stop < theta2 < 90, A > 0.
// In floating point the logistic reaches 1 past u ~ 37 and 0 past u ~ -745, and exp() 0 or inf:
// a fit running to a bound (which fit() flags as unconstrained) would then leave the open
// interval and the curve would refuse its own fit (seen on a smoke-size AR 1.5 set under the
// sanitizers' build, theta1 = 0), so the mapped values are kept strictly inside.
constexpr double kInside = 1e-12;
double inside(double s) { return std::clamp(s, kInside, 1.0 - kInside); }
struct Mapping {
  double thetaMin, thetaMax;
  Eigen::Vector3d natural(const Eigen::Vector3d& u) const {
    return {thetaMin * inside(logistic(u[0])), thetaMax + (90.0 - thetaMax) * inside(logistic(u[1])),
            std::exp(std::clamp(u[2], -700.0, 700.0))};
  }
  Eigen::Vector3d unconstrained(const Eigen::Vector3d& q) const {
    return {logit(q[0] / thetaMin), logit((q[1] - thetaMax) / (90.0 - thetaMax)), std::log(q[2])};
  }
};

double modelThetaDeg(double h, double t1Deg, double t2Deg, double A) {
  const double t = (A * std::tan(t2Deg * kDeg) + h * std::tan(t1Deg * kDeg)) / (A + h);
  return std::atan(t) / kDeg;
}

}  // namespace

HstopCurve::HstopCurve(double theta1Deg, double theta2Deg, double A,
                       const Eigen::Matrix3d& covariance)
    : theta1Deg_(theta1Deg), theta2Deg_(theta2Deg), A_(A), covariance_(covariance) {
  if (!(theta1Deg > 0.0 && theta1Deg < theta2Deg && theta2Deg < 90.0))
    throw FlowruleError("h_stop curve: needs 0 < theta1 < theta2 < 90 degrees (got theta1 = " +
                        std::to_string(theta1Deg) + ", theta2 = " + std::to_string(theta2Deg) + ")");
  if (!(A > 0.0) || !std::isfinite(A))
    throw FlowruleError("h_stop curve: needs A > 0 (got " + std::to_string(A) + ")");
  tan1_ = std::tan(theta1Deg * kDeg);
  tan2_ = std::tan(theta2Deg * kDeg);
}

double HstopCurve::hstop(double thetaDeg) const {
  const double t = std::tan(thetaDeg * kDeg);
  if (t <= tan1_) return std::numeric_limits<double>::infinity();
  if (t >= tan2_) return 0.0;
  return A_ * (tan2_ - t) / (t - tan1_);
}

double HstopCurve::thetaStopDeg(double h) const { return std::atan(muStop(h)) / kDeg; }

double HstopCurve::hstopStdError(double thetaDeg) const {
  const double t = std::tan(thetaDeg * kDeg);
  if (t <= tan1_ || t >= tan2_) return std::numeric_limits<double>::quiet_NaN();
  const double sec1 = 1.0 + tan1_ * tan1_, sec2 = 1.0 + tan2_ * tan2_;
  // d h/d theta1, d h/d theta2 (per degree), d h/d A
  const Eigen::Vector3d g(A_ * (tan2_ - t) / ((t - tan1_) * (t - tan1_)) * sec1 * kDeg,
                          A_ / (t - tan1_) * sec2 * kDeg, (tan2_ - t) / (t - tan1_));
  return std::sqrt(g.dot(covariance_ * g));
}

double HstopCurve::thetaStopStdErrorDeg(double h) const {
  const double T = muStop(h);
  const double dThetadT = 1.0 / (1.0 + T * T) / kDeg;
  const double sec1 = 1.0 + tan1_ * tan1_, sec2 = 1.0 + tan2_ * tan2_;
  const Eigen::Vector3d g(dThetadT * h / (A_ + h) * sec1 * kDeg,
                          dThetadT * A_ / (A_ + h) * sec2 * kDeg,
                          dThetadT * h * (tan2_ - tan1_) / ((A_ + h) * (A_ + h)));
  return std::sqrt(g.dot(covariance_ * g));
}

bool HstopFit::wellConstrained() const {
  return std::all_of(parameters.begin(), parameters.end(),
                     [](const ParameterEstimate& p) { return p.constrained; });
}

HstopFit HstopCurve::fit(const std::vector<HstopPoint>& points) {
  const int n = static_cast<int>(points.size());
  if (n < 4)
    throw FlowruleError("h_stop fit: " + std::to_string(n) +
                        " stopping points cannot constrain theta1, theta2 and A (need at least 4)");
  bool weighted = true;
  double thetaMin = 90.0, thetaMax = 0.0;
  for (const auto& p : points) {
    if (!(p.H > 0.0) || !std::isfinite(p.H))
      throw FlowruleError("h_stop fit: thickness H must be > 0 (got " + std::to_string(p.H) + ")");
    if (!(p.thetaStopDeg > 0.0 && p.thetaStopDeg < 90.0))
      throw FlowruleError("h_stop fit: theta_stop must be in (0, 90) degrees (got " +
                          std::to_string(p.thetaStopDeg) + ")");
    if (!(p.thetaStopErr > 0.0)) weighted = false;
    thetaMin = std::min(thetaMin, p.thetaStopDeg);
    thetaMax = std::max(thetaMax, p.thetaStopDeg);
  }
  // The points must trace a decreasing curve: the thinnest layer needs the steepest slope.
  // (Rank correlation would be kinder to noise; a fit through flat data is still allowed but
  // will report theta2 or A as unconstrained.)
  const Mapping map{thetaMin, thetaMax};

  auto residualsNatural = [&](const Eigen::VectorXd& q, Eigen::VectorXd& r) {
    for (int i = 0; i < n; ++i) {
      const double sigma = weighted ? points[i].thetaStopErr : 1.0;
      r[i] = (points[i].thetaStopDeg - modelThetaDeg(points[i].H, q[0], q[1], q[2])) / sigma;
    }
  };
  LeastSquaresProblem unconstrained;
  unconstrained.parameterCount = 3;
  unconstrained.residualCount = n;
  unconstrained.residuals = [&](const Eigen::VectorXd& u, Eigen::VectorXd& r) {
    residualsNatural(map.natural(u), r);
  };

  // Coarse scan of the admissible region for starting values.
  struct Candidate { double chi2; Eigen::Vector3d u; };
  std::vector<Candidate> candidates;
  Eigen::VectorXd r(n);
  const double below[] = {0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 4.0, 8.0};
  const double above[] = {0.1, 0.3, 1.0, 2.0, 4.0, 8.0, 16.0, 30.0};
  const double amps[] = {0.05, 0.2, 0.5, 1.0, 2.0, 5.0, 20.0};
  for (double db : below) {
    const double t1 = thetaMin - db;
    if (t1 <= 0.01 * thetaMin) continue;
    for (double da : above) {
      const double t2 = thetaMax + da;
      if (t2 >= 89.99) continue;
      for (double a : amps) {
        const Eigen::Vector3d u = map.unconstrained({t1, t2, a});
        Eigen::VectorXd uu = u;
        unconstrained.residuals(uu, r);
        if (r.allFinite()) candidates.push_back({r.squaredNorm(), u});
      }
    }
  }
  if (candidates.empty()) throw FlowruleError("h_stop fit: no admissible starting values");
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& x, const Candidate& y) { return x.chi2 < y.chi2; });

  LeastSquaresResult best;
  best.chi2 = std::numeric_limits<double>::infinity();
  const std::size_t starts = std::min<std::size_t>(5, candidates.size());
  for (std::size_t k = 0; k < starts; ++k) {
    LeastSquaresResult res = levenbergMarquardt(unconstrained, candidates[k].u);
    if (res.chi2 < best.chi2) best = res;
  }

  const Eigen::Vector3d u = best.parameters;
  const Eigen::Vector3d q = map.natural(u);

  // Covariance in the natural parameters (theta1, theta2 in degrees, A): independent of the
  // reparametrisation to first order, and meaningful even where the mapping saturates.
  LeastSquaresProblem natural;
  natural.parameterCount = 3;
  natural.residualCount = n;
  natural.residuals = residualsNatural;
  Eigen::MatrixXd jac;
  numericalJacobian(natural, q, jac);
  HstopFit fit;
  fit.weighted = weighted;
  fit.leastSquares = best;
  fit.leastSquares.parameters = q;
  fit.leastSquares.covariance =
      residualScaledCovariance(jac, best.residualVariance(), &fit.leastSquares.singularValues);
  const Eigen::Matrix3d cov = fit.leastSquares.covariance;

  const char* names[] = {"theta1", "theta2", "A"};
  for (int j = 0; j < 3; ++j) {
    ParameterEstimate e;
    e.name = names[j];
    e.value = q[j];
    e.stdError = std::sqrt(std::max(0.0, cov(j, j)));
    std::ostringstream why;
    const double s = j < 2 ? logistic(u[j]) : 0.5;
    if (j == 0 && s > 1.0 - 1e-6)
      why << "theta1 runs into the smallest theta_stop (" << thetaMin
          << " deg): add thicker layers to pin it down";
    else if (j == 0 && s < 1e-6)
      why << "theta1 runs to 0 deg: the data do not show a divergence of h_stop";
    else if (j == 1 && s > 1.0 - 1e-6)
      why << "theta2 runs to 90 deg: add thinner layers (small H) to pin it down";
    else if (j == 1 && s < 1e-6)
      why << "theta2 runs into the largest theta_stop (" << thetaMax << " deg)";
    else if (j == 2 && (u[2] > std::log(1e4) || u[2] < std::log(1e-4)))
      why << "A runs to " << q[2] << ": the data cannot fix the curve's shape";
    else if (!std::isfinite(e.stdError))
      why << names[j] << " is not identifiable from these points (singular fit)";
    else if (e.stdError >= std::fabs(e.value))
      why << names[j] << " has a standard error (" << e.stdError
          << ") as large as its value: widen the range of H";
    e.note = why.str();
    e.constrained = e.note.empty();
    fit.parameters.push_back(e);
  }
  // An unidentifiable parameter keeps its infinite variance: the curve's prediction errors
  // then say so instead of pretending to be exact.
  fit.curve = HstopCurve(q[0], q[1], q[2], cov);
  return fit;
}

}  // namespace granflow::flowrule
