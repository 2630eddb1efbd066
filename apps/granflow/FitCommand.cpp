// granflow fit: a DEM campaign (steady-flow and h_stop tables) -> calibration (paper Table 2
// and Eq. 4), with figures of paper Figs. 2 and 3.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "Commands.hpp"
#include "granflow/app/CalibrationIO.hpp"
#include "granflow/app/ContractTables.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/Figures.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/flowrule/CampaignFit.hpp"
#include "granflow/flowrule/Error.hpp"

namespace granflow::cli {
namespace {

struct FitOptions {
  std::string steady, hstop, out;
  bool gamma = false, noFigures = false;
};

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
  s << t.file.string() << ": AR " << ar << " has " << where.size() << " " << what
    << " row(s) (";
  for (std::size_t i = 0; i < where.size(); ++i) s << (i ? ", " : "") << where[i].substr(where[i].rfind(':') + 1);
  s << "), too few to fit (need at least " << need << ")";
  throw app::InputError(s.str());
}

void printTable(const flowrule::CampaignFit& fit, std::ostream& out) {
  out << "Flow-rule fit (paper Table 2 layout; errors are standard errors from the "
         "residual-scaled covariance)\n";
  out << std::left << std::setw(6) << "AR" << std::setw(18) << "theta1 (deg)" << std::setw(18)
      << "theta2 (deg)" << std::setw(16) << "A" << std::setw(18) << "beta";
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
    out << std::left << std::setw(6) << ar.str() << std::setw(18) << cell(p[0], 2)
        << std::setw(18) << cell(p[1], 2) << std::setw(16) << cell(p[2], 2) << std::setw(18)
        << cell(f.froude.parameters[0], 4);
    if (gamma) out << std::setw(18) << cell(f.froude.parameters[1], 4);
    out << std::setw(18) << cell(f.pjfr.parameters[0], 4) << std::setw(8) << f.hstopPoints.size()
        << f.steadyPoints.size() << "\n";
  }
  for (const auto& n : notes) out << "  * " << n << "\n";
  if (fit.sigmoid) {
    const auto& s = fit.sigmoid->parameters;
    out << "\nbeta(AR) sigmoid, Eq. 4 (unweighted): A0 = " << pm(s[0].value, s[0].stdError, 3)
        << ", A1 = " << pm(s[1].value, s[1].stdError, 3) << ", A2 = " << pm(s[2].value, s[2].stdError, 3)
        << ", p = " << pm(s[3].value, s[3].stdError, 1) << "\n";
  } else {
    out << "\nbeta(AR) sigmoid: not fitted (needs >= 5 aspect ratios, have " << fit.perAR.size() << ")\n";
  }
}

int runFit(const FitOptions& o) {
  const app::RunRecord record(commandLine(), "");
  const app::SteadyTable steady = app::readSteadyTable(o.steady);
  const app::HstopTable hstop = app::readHstopTable(o.hstop);
  for (const auto& p : steady.points) requireRows(hstop, p.AR, 4, "h_stop");
  for (const auto& p : steady.points) requireRows(steady, p.AR, o.gamma ? 4 : 3, "steady-flow");
  flowrule::CampaignFit fit;
  try {
    fit = flowrule::fitCampaign(steady.points, hstop.points, o.gamma);
  } catch (const flowrule::FlowruleError& e) {
    throw app::InputError(o.steady + " + " + o.hstop + ": " + e.what());
  }
  printTable(fit, std::cout);

  app::OutputStage stage(o.out);
  const std::string comment = "granflow fit of " + o.steady + " and " + o.hstop;
  stage.writeText("calibration.csv", app::calibrationCsv(*fit.calibration, comment));
  if (fit.sigmoid) stage.writeText("sigmoid.csv", app::sigmoidCsv(fit.sigmoid->sigmoid, comment));

  // The points as fitted, for figures and for checking by eye.
  app::CsvWriter pts({"AR", "theta_deg", "h", "u", "h_over_hstop", "Fr", "Fr_err", "pjfr_x"});
  app::CsvWriter hpts({"AR", "H", "theta_stop_deg", "theta_stop_err"});
  for (const auto& f : fit.perAR) {
    const flowrule::PjfrLaw shape(1.0, 0.0, f.hstop.curve);
    for (std::size_t i = 0; i < f.steadyPoints.size(); ++i) {
      const auto& p = f.steadyPoints[i];
      pts.row({f.AR, p.thetaDeg, p.h, p.u, f.froude.x[i], f.froude.y[i], p.froudeError(),
               shape.scaledThickness(p.h, p.thetaDeg)});
    }
    for (const auto& p : f.hstopPoints) hpts.row({f.AR, p.H, p.thetaStopDeg, p.thetaStopErr});
  }
  stage.writeText("steady_points.csv", pts.str());
  stage.writeText("hstop_points.csv", hpts.str());

  {
    app::Hdf5Writer h5(stage.stage("calibration.h5"));
    app::writeCalibration(h5, *fit.calibration);
    app::writeSteadyTable(h5, steady.points);
    app::writeHstopTable(h5, hstop.points);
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
  std::cout << "\nwrote";
  for (const auto& p : written) std::cout << " " << p.string();
  std::cout << "\n";
  if (!o.noFigures && app::drawFigure("fit_figures.py", {o.out}, std::cerr))
    std::cout << "figures: " << o.out << "/hstop.png, froude.png, pjfr.png"
              << (fit.sigmoid ? ", beta_sigmoid.png" : "") << "\n";
  return 0;
}

}  // namespace

void addFitCommand(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("fit", "fit h_stop(theta) (Eq. 1), Fr = beta h/h_stop (Eq. 2), PJFR (Eq. 9) "
                                        "per AR and the beta(AR) sigmoid (Eq. 4) to a DEM campaign");
  auto o = std::make_shared<FitOptions>();
  cmd->add_option("--steady", o->steady,
                  "steady-flow table, CSV or HDF5: AR,theta_deg,H,h,u[,h_err,u_err] (lengths in d, u in sqrt(g d))")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--hstop", o->hstop, "h_stop table, CSV or HDF5: AR,H,theta_stop_deg[,theta_stop_err] (H in d, angles in deg)")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "output directory (calibration.csv, sigmoid.csv, calibration.h5, figures)")
      ->required();
  cmd->add_flag("--gamma", o->gamma, "fit the intercept: Fr = beta h/h_stop - gamma");
  cmd->add_flag("--no-figures", o->noFigures, "write data only");
  cmd->callback([&run, o] { run = [o] { return runFit(*o); }; });
}

}  // namespace granflow::cli
