#include "granflow/app/OutputLayout.hpp"
#include "granflow/app/FitReport.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "granflow/app/CalibrationIO.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/Figures.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/flowrule/Error.hpp"
#include "granflow/flowrule/PjfrLaw.hpp"

namespace granflow::app {
namespace {

std::string pm(double v, double e, int prec) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v << " ± " << e;
  return s.str();
}

// Too few rows for an AR: name the file and the lines.
template <class Table>
void requireRows(const Table& t, double ar, std::size_t need, const char* what) {
  std::vector<std::string> where;
  for (std::size_t i = 0; i < t.points.size(); ++i)
    if (std::fabs(t.points[i].AR - ar) < 1e-9) where.push_back(t.where[i]);
  if (where.size() >= need || where.empty()) return;
  std::ostringstream s;
  s << t.file.string() << ": AR " << ar << " has " << where.size() << " " << what << " row(s) (";
  for (std::size_t i = 0; i < where.size(); ++i) s << (i ? ", " : "") << where[i].substr(where[i].rfind(':') + 1);
  s << "), too few to fit (need at least " << need << ")";
  throw InputError(s.str());
}

}  // namespace

void printFitTable(const flowrule::CampaignFit& fit, std::ostream& out) {
  out << "Flow-rule fit (paper Table 2 layout; errors are standard errors from the "
         "residual-scaled covariance)\n";
  out << std::left << std::setw(6) << "AR" << std::setw(18) << "theta1 (deg)" << std::setw(18) << "theta2 (deg)" << std::setw(16)
      << "A" << std::setw(18) << "beta";
  const bool gamma = !fit.perAR.empty() && fit.perAR.front().froude.law.hasGamma();
  if (gamma) out << std::setw(18) << "gamma";
  out << std::setw(18) << "beta_PJFR" << "n_hstop n_steady\n";
  std::vector<std::string> notes;
  for (const auto& f : fit.perAR) {
    const auto& p = f.hstop.parameters;
    auto cell = [&](const flowrule::ParameterEstimate& e, int prec) {
      if (!e.constrained) notes.push_back("AR " + std::to_string(f.AR).substr(0, 4) + ": " + e.note);
      return pm(e.value, e.stdError, prec) + (e.constrained ? "" : " *");
    };
    std::ostringstream ar;
    ar << std::fixed << std::setprecision(2) << f.AR;
    out << std::left << std::setw(6) << ar.str() << std::setw(18) << cell(p[0], 2) << std::setw(18) << cell(p[1], 2) << std::setw(16)
        << cell(p[2], 2) << std::setw(18) << cell(f.froude.parameters[0], 4);
    if (gamma) out << std::setw(18) << cell(f.froude.parameters[1], 4);
    out << std::setw(18) << cell(f.pjfr.parameters[0], 4) << std::setw(8) << f.hstopPoints.size() << f.steadyPoints.size() << "\n";
    for (const auto& x : f.exclusions) notes.push_back("AR " + std::to_string(f.AR).substr(0, 4) + ": " + x);
  }
  for (const auto& n : notes) out << "  * " << n << "\n";
  if (fit.sigmoid) {
    const auto& s = fit.sigmoid->parameters;
    out << "\nbeta(AR) sigmoid, Eq. 4 (unweighted): A0 = " << pm(s[0].value, s[0].stdError, 3) << ", A1 = " << pm(s[1].value, s[1].stdError, 3)
        << ", A2 = " << pm(s[2].value, s[2].stdError, 3) << ", p = " << pm(s[3].value, s[3].stdError, 1) << "\n";
  } else {
    out << "\nbeta(AR) sigmoid: not fitted (needs >= 5 aspect ratios, have " << fit.perAR.size()
        << "); runout and compare use beta of the calibrated rows only\n";
  }
}

flowrule::CampaignFit fitAndWrite(const SteadyTable& steady, const HstopTable& hstop, const std::filesystem::path& dir,
                                  const FitRequest& req, const RunRecord& record, std::ostream& out, std::ostream& warn) {
  for (const auto& p : steady.points) requireRows(hstop, p.AR, 4, "h_stop");
  for (const auto& p : steady.points) requireRows(steady, p.AR, req.gamma ? 4 : 3, "steady-flow");
  flowrule::CampaignFit fit;
  try {
    fit = flowrule::fitCampaign(steady.points, hstop.points, req.gamma, req.origin);
  } catch (const flowrule::FlowruleError& e) {
    throw InputError(steady.file.string() + " + " + hstop.file.string() + ": " + e.what());
  }
  printFitTable(fit, out);

  OutputStage stage(dir);
  stage.writeText("calibration.csv", calibrationCsv(*fit.calibration, req.origin));
  if (fit.sigmoid) stage.writeText("sigmoid.csv", sigmoidCsv(fit.sigmoid->sigmoid, req.origin));

  // The points as fitted, for figures and for checking by eye.
  CsvWriter pts({"AR", "theta_deg", "h", "u", "h_over_hstop", "Fr", "Fr_err", "pjfr_x"});
  CsvWriter hpts({"AR", "H", "theta_stop_deg", "theta_stop_err"});
  for (const auto& f : fit.perAR) {
    const flowrule::PjfrLaw shape(1.0, 0.0, f.hstop.curve);
    for (std::size_t i = 0; i < f.steadyPoints.size(); ++i) {
      const auto& p = f.steadyPoints[i];
      pts.row({f.AR, p.thetaDeg, p.h, p.u, f.froude.x[i], f.froude.y[i], p.froudeError(), shape.scaledThickness(p.h, p.thetaDeg)});
    }
    for (const auto& p : f.hstopPoints) hpts.row({f.AR, p.H, p.thetaStopDeg, p.thetaStopErr});
  }
  stage.writeText("steady_points.csv", pts.str());
  stage.writeText("hstop_points.csv", hpts.str());
  {
    Hdf5Writer h5(stage.stage("calibration.h5"), calibrationFitLayout());
    writeCalibration(h5, *fit.calibration);
    writeSteadyTable(h5, steady.points);
    writeHstopTable(h5, hstop.points);
    std::vector<double> pjfr, pjfrErr;
    for (const auto& f : fit.perAR) {
      pjfr.push_back(f.pjfr.law.beta());
      pjfrErr.push_back(f.pjfr.parameters[0].stdError);
    }
    h5.dataset("/calibration/beta_pjfr", pjfr);
    h5.dataset("/calibration/beta_pjfr_err", pjfrErr);
    record.write(h5, "/");
    h5.close();
  }
  const auto written = stage.commit();
  out << "\nwrote";
  for (const auto& p : written) out << " " << p.string();
  out << "\n";
  if (req.figures && drawFigure("fit_figures.py", {dir.string()}, warn))
    out << "figures: " << dir.string() << "/hstop.png, froude.png, pjfr.png" << (fit.sigmoid ? ", beta_sigmoid.png" : "") << "\n";
  return fit;
}

}  // namespace granflow::app
