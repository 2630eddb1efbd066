// granflow fit: a DEM campaign (steady-flow and h_stop tables) -> calibration (paper Table 2
// and Eq. 4), with figures of paper Figs. 2 and 3.
#include <iostream>

#include "Commands.hpp"
#include "granflow/app/FitReport.hpp"
#include "granflow/app/RunRecord.hpp"

namespace granflow::cli {
namespace {

struct FitOptions {
  std::string steady, hstop, out;
  bool gamma = false, noFigures = false;
};

int runFit(const FitOptions& o) {
  const app::RunRecord record(commandLine(), "");
  const app::SteadyTable steady = app::readSteadyTable(o.steady);
  const app::HstopTable hstop = app::readHstopTable(o.hstop);
  app::FitRequest request;
  request.gamma = o.gamma;
  request.figures = !o.noFigures;
  request.origin = "granflow fit of " + o.steady + " and " + o.hstop;
  if (steady.synthetic || hstop.synthetic)
    request.origin = "fit of SYNTHETIC data (granflow synth), not of a DEM campaign: " + request.origin;
  app::fitAndWrite(steady, hstop, o.out, request, record, std::cout, std::cerr);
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
