#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "TestSupport.hpp"
#include "granflow/app/CalibrationIO.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"

using namespace granflow::app;
using namespace granflow::flowrule;
using granflow::test::TempDir;

TEST_CASE("The paper Table 2 CSV (examples/data) reads as the embedded calibration", "[calibration][io]") {
  const Calibration c = readCalibration(std::string(GRANFLOW_EXAMPLES_DIR) + "/data/paper_table2.csv");
  const Calibration& e = embeddedCalibration();
  REQUIRE(c.rows().size() == e.rows().size());
  for (std::size_t i = 0; i < c.rows().size(); ++i) {
    CHECK(c.rows()[i].AR == e.rows()[i].AR);
    CHECK(c.rows()[i].theta2Deg == e.rows()[i].theta2Deg);
    CHECK(c.rows()[i].beta == e.rows()[i].beta);
  }
  CHECK(c.sigmoid()->A0() == Approx(e.sigmoid()->A0()).epsilon(1e-9));
}

TEST_CASE("Calibrations round-trip through CSV and HDF5 (covariances in HDF5)", "[calibration][io]") {
  TempDir d;
  std::vector<CalibrationRow> rows = embeddedCalibration().rows();
  Eigen::Matrix3d cov;
  cov << 0.01, 0.002, -0.001, 0.002, 4.0, -0.6, -0.001, -0.6, 0.1;
  for (auto& r : rows) { r.hstopCovariance = cov; r.theta3Deg = r.theta1Deg + 1.0; r.theta3Err = 0.1; }
  const Calibration cal(rows, embeddedCalibration().sigmoid(), "test");
  d.write("c.csv", calibrationCsv(cal, ""));
  {
    Hdf5Writer h(d / "c.h5");
    writeCalibration(h, cal);
  }
  const Calibration fromCsv = readCalibration(d / "c.csv");
  const Calibration fromH5 = readCalibration(d / "c.h5");
  for (const auto* c : {&fromCsv, &fromH5}) {
    REQUIRE(c->rows().size() == rows.size());
    CHECK(c->rows()[3].A == rows[3].A);
    CHECK(*c->rows()[3].theta3Deg == Approx(rows[3].theta3Deg.value()));
  }
  REQUIRE(fromH5.rows()[2].hstopCovariance);
  CHECK((*fromH5.rows()[2].hstopCovariance - cov).norm() == 0.0);
  CHECK_FALSE(fromCsv.rows()[2].hstopCovariance);
  CHECK(fromH5.sigmoid()->p() == embeddedCalibration().sigmoid()->p());
}

TEST_CASE("Inconsistent calibration files are errors naming the line", "[calibration][io]") {
  TempDir d;
  const std::string head = "AR,theta1,theta1_err,theta2,theta2_err,A,A_err,beta,beta_err\n";
  const auto f = d.write("bad.csv", head + "1.0,19.4,0.04,37.7,3.0,1.65,0.4,0.219,0.002\n1.5,30,0.1,25,1,1,0.1,0.4,0.01\n");
  CHECK_THROWS_WITH(readCalibration(f), Catch::Contains("bad.csv:3") && Catch::Contains("theta1 < theta2"));
  const auto g = d.write("neg.csv", head + "1.0,19.4,-0.04,37.7,3.0,1.65,0.4,0.219,0.002\n");
  CHECK_THROWS_WITH(readCalibration(g), Catch::Contains("neg.csv:2") && Catch::Contains(">= 0"));
  const auto big = d.write("ar11.csv", head + "11.0,19.4,0.04,37.7,3.0,1.65,0.4,0.219,0.002\n");
  CHECK_THROWS_WITH(readCalibration(big), Catch::Contains("ar11.csv:2") && Catch::Contains("AR = 11") && Catch::Contains("[1, 10]"));
  // HDF5 covariances: NaN, or a negative variance, are refused by row.
  std::vector<CalibrationRow> rows = embeddedCalibration().rows();
  for (const auto& [name, value] : std::vector<std::pair<std::string, double>>{{"nan.h5", std::nan("")}, {"neg.h5", -4.0}}) {
    Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 0.01;
    cov(1, 1) = value;
    std::vector<CalibrationRow> damaged = rows;
    damaged[1].hstopCovariance = cov;
    {
      Hdf5Writer h(d / name);
      writeCalibration(h, Calibration(damaged, embeddedCalibration().sigmoid(), "test"));
    }
    CHECK_THROWS_WITH(readCalibration(d / name), Catch::Contains(name + ": /calibration row 2") && Catch::Contains("covariance"));
  }
}

TEST_CASE("A calibration whose fit could not bound a parameter reads back from CSV as from HDF5", "[calibration][io]") {
  // granflow fit writes an unconstrained parameter's error as inf (a singular covariance, e.g.
  // theta2 run to 90 deg); the CSV it writes must be readable, like the HDF5.
  TempDir d;
  std::vector<CalibrationRow> rows = embeddedCalibration().rows();
  rows[0].theta1Err = std::numeric_limits<double>::infinity();
  rows[0].AErr = std::numeric_limits<double>::infinity();
  const Calibration cal(rows, std::nullopt, "test");
  d.write("c.csv", calibrationCsv(cal, ""));
  {
    Hdf5Writer h(d / "c.h5");
    writeCalibration(h, cal);
  }
  for (const auto& f : {d / "c.csv", d / "c.h5"}) {
    const Calibration c = readCalibration(f);
    CHECK(std::isinf(c.rows()[0].theta1Err));
    CHECK(c.rows()[0].theta1Deg == rows[0].theta1Deg);
    CHECK(c.rows()[1].theta1Err == rows[1].theta1Err);
  }
  // A value (not an error) that is infinite is still refused, by line.
  std::string text = calibrationCsv(cal, "");
  const auto at = text.find("\n1,");
  REQUIRE(at != std::string::npos);
  text.replace(at + 3, text.find(',', at + 3) - (at + 3), "inf");
  CHECK_THROWS_WITH(readCalibration(d.write("bad.csv", text)), Catch::Contains("'theta1' is inf (must be finite)"));
}
