#include "granflow/app/OutputLayout.hpp"
#include "granflow/app/CalibrationReport.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <numbers>

#include "granflow/app/CalibrationIO.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/Figures.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/Scene.hpp"
#include "granflow/flowrule/Error.hpp"

namespace granflow::app {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

const std::vector<std::string>& calibrationReportSections() {
  static const std::vector<std::string> s = {"calibration", "material", "calibration_report", "output"};
  return s;
}

void runCalibrationReport(const Scene& scene, const RunIo& io) {
  const RunRecord record(io.command, scene.resolvedToml());
  const auto cal = calibrationFromScene(scene);
  const auto law = frictionLawFromScene(scene, cal);
  const auto& c = *cal.calibration;
  const std::vector<double>& arList = scene.reals("calibration_report", "ar");
  for (double ar : arList) {
    try {
      (void)c.at(ar, cal.options);
    } catch (const flowrule::FlowruleError& e) {
      scene.fail("calibration_report", "ar", e.what());
    }
  }
  const double hMax = scene.real("calibration_report", "map_h_max");
  const double frMax = scene.real("calibration_report", "map_froude_max");
  const double thetaMax = scene.real("calibration_report", "theta_max_deg");
  const std::string dir = scene.text("output", "dir");

  // Terminal summary.
  io.out << "calibration: " << c.source() << "\n"
            << std::left << std::setw(6) << "AR" << std::setw(10) << "theta1" << std::setw(10)
            << "theta2" << std::setw(8) << "A" << std::setw(10) << "beta" << std::setw(12)
            << "beta(Eq.4)" << std::setw(14) << "h_stop(32deg)" << "theta3\n";
  for (const auto& r : c.rows()) {
    const auto rule = c.at(r.AR, cal.options);
    const double t3 = std::atan(rule.muStart(std::numeric_limits<double>::infinity()) ) / kDeg;
    io.out << std::fixed << std::setprecision(2) << std::setw(6) << r.AR << std::setw(10)
              << r.theta1Deg << std::setw(10) << r.theta2Deg << std::setw(8) << r.A
              << std::setprecision(3) << std::setw(10) << r.beta << std::setw(12)
              << (c.sigmoid() ? c.sigmoid()->beta(r.AR) : r.beta) << std::setprecision(2)
              << std::setw(14) << rule.hstop(32.0) << t3 << "\n";
  }
  if (c.sigmoid()) {
    const auto& s = *c.sigmoid();
    const auto& cv = s.covariance();
    io.out << std::setprecision(3) << "Eq. 4 refit: A0 = " << s.A0() << " ± " << std::sqrt(cv(0, 0))
              << ", A1 = " << s.A1() << " ± " << std::sqrt(cv(1, 1)) << ", A2 = " << s.A2() << " ± "
              << std::sqrt(cv(2, 2)) << ", p = " << std::setprecision(1) << s.p() << " ± "
              << std::sqrt(cv(3, 3)) << "  (paper: 1.46, 0.22, 0.53, 17.83)\n";
  }
  io.out << "mu_b map: " << law->describe() << "\n" << std::defaultfloat;

  // beta(AR)
  CsvWriter betaCsv({"AR", "beta", "beta_err", "beta_published"});
  record.write(betaCsv);
  const auto published = flowrule::publishedSigmoid();
  std::vector<double> gridAR, gridBeta, gridBetaErr;
  for (int i = 0; i <= 200; ++i) {
    const double ar = c.arMin() + (c.arMax() - c.arMin()) * i / 200.0;
    const double beta = c.beta(ar, cal.options.betaSource);
    const double err = (c.sigmoid() && cal.options.betaSource != flowrule::BetaSource::Rows)
                           ? c.sigmoid()->betaStdError(ar) : std::numeric_limits<double>::quiet_NaN();
    betaCsv.row({ar, beta, err, published.beta(ar)});
    gridAR.push_back(ar);
    gridBeta.push_back(beta);
    gridBetaErr.push_back(err);
  }
  // h_stop(theta) per AR, with the delta-method band where the AR is a calibration row.
  CsvWriter hsCsv({"AR", "theta_deg", "hstop", "hstop_err"});
  record.write(hsCsv);
  std::vector<double> hsAll;
  const int nTheta = 241;
  std::vector<double> thetas;
  for (int i = 0; i < nTheta; ++i) thetas.push_back(15.0 + (thetaMax - 15.0) * i / (nTheta - 1));
  for (double ar : arList) {
    const auto rule = c.at(ar, cal.options);
    const flowrule::CalibrationRow* row = nullptr;
    for (const auto& r : c.rows()) if (std::fabs(r.AR - ar) < 1e-9) row = &r;
    for (double th : thetas) {
      const double hs = rule.hstop(th);
      const double err = row ? row->curve().hstopStdError(th) : std::numeric_limits<double>::quiet_NaN();
      hsCsv.row({ar, th, std::isfinite(hs) ? hs : std::numeric_limits<double>::quiet_NaN(), err});
      hsAll.push_back(std::isfinite(hs) ? hs : std::numeric_limits<double>::quiet_NaN());
    }
  }
  // mu_b(h, Fr) of the scene's law.
  CsvWriter muCsv({"h", "Fr", "mu_b", "branch"});
  record.write(muCsv);
  muCsv.comment("law: " + law->describe() + "; branch: 0 coulomb, 1 voellmy, 2 dynamic, 3 intermediate, 4 static");
  std::vector<double> mu;
  const int nh = 121, nf = 121;
  for (int i = 0; i < nh; ++i)
    for (int j = 0; j < nf; ++j) {
      const double h = hMax * (i + 0.5) / nh;
      const double fr = frMax * j / (nf - 1);
      const flowrule::BasalState s{h, fr, 1.0};
      const double m = law->mu(s);
      muCsv.row({h, fr, m, static_cast<double>(law->branch(s))});
      mu.push_back(m);
    }

  OutputStage stage(dir);
  stage.writeText("calibration.csv", calibrationCsv(c, "granflow calibration"));
  if (c.sigmoid()) stage.writeText("sigmoid.csv", sigmoidCsv(*c.sigmoid(), "granflow calibration"));
  stage.writeText("beta_sigmoid.csv", betaCsv.str());
  stage.writeText("hstop_curves.csv", hsCsv.str());
  stage.writeText("mu_map.csv", muCsv.str());
  {
    Hdf5Writer h5(stage.stage("calibration.h5"), calibrationReportLayout());
    writeCalibration(h5, c);
    h5.dataset("/report/beta/AR", gridAR);
    h5.dataset("/report/beta/beta", gridBeta);
    h5.dataset("/report/beta/beta_err", gridBetaErr);
    h5.dataset("/report/hstop/AR", arList);
    h5.dataset("/report/hstop/theta_deg", thetas);
    h5.dataset("/report/hstop/hstop", hsAll, {arList.size(), thetas.size()});
    h5.dataset("/report/mu_map/mu_b", mu, {static_cast<unsigned long long>(nh), static_cast<unsigned long long>(nf)});
    h5.attribute("/report/mu_map/mu_b", "law", law->describe());
    h5.attribute("/report/mu_map/mu_b", "axes", "h in d (cell centres of [0, map_h_max]) x Fr in [0, map_froude_max]");
    record.write(h5, "/");
    h5.close();
  }
  for (const auto& p : stage.commit()) io.out << "wrote " << p.string() << "\n";
  if (scene.flag("output", "figures") && drawFigure("calibration_figures.py", {dir}, io.err))
    io.out << "figures: " << dir << "/beta_sigmoid.png, hstop_curves.png, mu_map.png\n";
}


}  // namespace granflow::app
