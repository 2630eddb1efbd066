#include "granflow/flowrule/CalibrationSampler.hpp"

#include <sstream>

#include <cmath>
#include <numbers>

#include "granflow/flowrule/Error.hpp"

namespace granflow::flowrule {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

double modelTheta(double h, const Eigen::Vector3d& p) {
  return std::atan((p[2] * std::tan(p[1] * kDeg) + h * std::tan(p[0] * kDeg)) / (p[2] + h)) / kDeg;
}

// Lower Cholesky factor of a covariance; a semi-definite one falls back to the eigen-decomposition.
template <class M>
M factor(const M& c) {
  Eigen::LLT<M> llt(c);
  if (llt.info() == Eigen::Success) return llt.matrixL();
  Eigen::SelfAdjointEigenSolver<M> es(c);
  const auto vals = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return es.eigenvectors() * vals.asDiagonal();
}
}  // namespace

const std::vector<double>& reconstructionDesign() {
  static const std::vector<double> design{2, 4, 6, 8, 10, 15, 20, 25, 30, 35, 40};
  return design;
}

Eigen::Matrix3d reconstructHstopCovariance(const CalibrationRow& row, const std::vector<double>& design) {
  const Eigen::Vector3d p(row.theta1Deg, row.theta2Deg, row.A);
  Eigen::MatrixXd J(static_cast<Eigen::Index>(design.size()), 3);
  for (std::size_t i = 0; i < design.size(); ++i)
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d a = p, b = p;
      const double step = 1e-6 * std::max(1.0, std::fabs(p[j]));
      a[j] += step;
      b[j] -= step;
      J(static_cast<Eigen::Index>(i), j) = (modelTheta(design[i], a) - modelTheta(design[i], b)) / (2.0 * step);
    }
  const Eigen::Matrix3d fisher = J.transpose() * J;
  const Eigen::Matrix3d inv = fisher.inverse();
  const Eigen::Vector3d sd = inv.diagonal().cwiseSqrt();
  const Eigen::Matrix3d corr = sd.cwiseInverse().asDiagonal() * inv * sd.cwiseInverse().asDiagonal();
  const Eigen::Vector3d marginal(row.theta1Err, row.theta2Err, row.AErr);
  return marginal.asDiagonal() * corr * marginal.asDiagonal();
}

CalibrationSampler::CalibrationSampler(const Calibration& calibration) : calibration_(calibration) {
  for (const auto& r : calibration.rows()) {
    covariances_.push_back(r.curve().covariance());
    factors_.push_back(factor(covariances_.back()));
  }
  if (calibration.sigmoid()) sigmoidFactor_ = factor(Eigen::Matrix4d(calibration.sigmoid()->covariance()));
}

Calibration CalibrationSampler::draw(std::mt19937_64& rng) const {
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<CalibrationRow> rows = calibration_.rows();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    auto& r = rows[k];
    const auto& base = calibration_.rows()[k];
    for (int attempt = 0;; ++attempt) {
      if (attempt > 1000) {
        std::ostringstream why;
        why << "calibration sampling: 1000 draws of the AR " << base.AR << " row (theta1 = " << base.theta1Deg << " +- " << base.theta1Err
            << ", theta2 = " << base.theta2Deg << " +- " << base.theta2Err << " deg, A = " << base.A << " +- " << base.AErr
            << ") all left 0 < theta1 < theta2 < 90 deg, A > 0: its errors are too large to sample (a fit the data could not "
               "constrain); set [compare] calibration_uncertainty = false, or calibrate with more h_stop points";
        throw FlowruleError(why.str());
      }
      const Eigen::Vector3d z(unit(rng), unit(rng), unit(rng));
      const Eigen::Vector3d x = Eigen::Vector3d(base.theta1Deg, base.theta2Deg, base.A) + factors_[k] * z;
      const double beta = base.beta + base.betaErr * unit(rng);
      if (x[0] > 0.0 && x[0] < x[1] && x[1] < 90.0 && x[2] > 0.0 && beta > 0.0) {
        r.theta1Deg = x[0];
        r.theta2Deg = x[1];
        r.A = x[2];
        r.beta = beta;
        break;
      }
    }
  }
  std::optional<BetaSigmoid> sigmoid;
  if (const auto& s = calibration_.sigmoid()) {
    for (int attempt = 0;; ++attempt) {
      if (attempt > 1000) throw FlowruleError("calibration sampling: cannot draw a valid sigmoid");
      const Eigen::Vector4d z(unit(rng), unit(rng), unit(rng), unit(rng));
      const Eigen::Vector4d x = Eigen::Vector4d(s->A0(), s->A1(), s->A2(), s->p()) + sigmoidFactor_ * z;
      if (x[0] > 0.0 && x[3] > 0.0 && x[1] > 0.0 && x[2] > 0.0) {
        sigmoid = BetaSigmoid(x[0], x[1], x[2], x[3], s->covariance());
        break;
      }
    }
  }
  return Calibration(std::move(rows), sigmoid, calibration_.source() + " (Monte Carlo draw)");
}

}  // namespace granflow::flowrule
