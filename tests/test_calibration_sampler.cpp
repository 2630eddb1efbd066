#include <catch2/catch.hpp>
#include <random>

#include "granflow/flowrule/CalibrationSampler.hpp"
#include "granflow/flowrule/FrictionLaw.hpp"

using namespace granflow::flowrule;

TEST_CASE("Reconstructed Table 2 covariances keep the marginals and the theta2-A anti-correlation", "[sampler]") {
  for (const auto& row : embeddedCalibration().rows()) {
    const Eigen::Matrix3d c = reconstructHstopCovariance(row);
    CHECK(std::sqrt(c(0, 0)) == Approx(row.theta1Err).epsilon(1e-9));
    CHECK(std::sqrt(c(1, 1)) == Approx(row.theta2Err).epsilon(1e-9));
    CHECK(std::sqrt(c(2, 2)) == Approx(row.AErr).epsilon(1e-9));
    const double r23 = c(1, 2) / std::sqrt(c(1, 1) * c(2, 2));
    INFO("AR " << row.AR << " corr(theta2, A) = " << r23);
    CHECK(r23 < -0.9);
  }
}

TEST_CASE("Sampling with the reconstructed covariance narrows mu_b against independent marginals", "[sampler]") {
  const Calibration& cal = embeddedCalibration();
  const CalibrationSampler sampler(cal);
  // The same calibration with the covariance forced diagonal (independent marginals).
  std::vector<CalibrationRow> rows = cal.rows();
  for (auto& r : rows) {
    Eigen::Matrix3d d = Eigen::Matrix3d::Zero();
    d.diagonal() << r.theta1Err * r.theta1Err, r.theta2Err * r.theta2Err, r.AErr * r.AErr;
    r.hstopCovariance = d;
  }
  const Calibration independent(rows, cal.sigmoid(), "independent");
  const CalibrationSampler naive(independent);
  std::mt19937_64 rng(11);
  auto spread = [&](const CalibrationSampler& s) {
    double sum = 0.0, sum2 = 0.0;
    const int n = 2000;
    for (int k = 0; k < n; ++k) {
      const Calibration c = s.draw(rng);
      const double mu = PouliquenForterreFriction(c.at(1.0), 1e-3).muStatic(10.0);  // mu_start(10 d)
      sum += mu;
      sum2 += mu * mu;
    }
    return std::sqrt(sum2 / n - (sum / n) * (sum / n));
  };
  const double correlated = spread(sampler), uncorrelated = spread(naive);
  INFO("sd mu_start(10d, AR 1): reconstructed " << correlated << ", independent " << uncorrelated);
  CHECK(uncorrelated > 3.0 * correlated);  // measured: 4.5x at AR 1
}
