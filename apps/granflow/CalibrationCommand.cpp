// granflow calibration: draw a calibration (the embedded paper Table 2 + refitted Eq. 4 by
// default): the beta(AR) sigmoid, the Eq. 1 h_stop(theta) curves per AR, and a mu_b(h, Fr)
// map of the scene's friction law. The work is app::runCalibrationReport.
#include <iostream>

#include "Commands.hpp"
#include "granflow/app/CalibrationReport.hpp"

namespace granflow::cli {
namespace {

int runCalibration(const SceneOptions& o) {
  const app::Scene scene = app::Scene::load(o.scene, app::calibrationReportSections(), o.overrides);
  app::runCalibrationReport(scene, app::RunIo{std::cout, std::cerr, {}, commandLine(), {}});
  return 0;
}

}  // namespace

void addCalibrationCommand(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand(
      "calibration", "draw a calibration: beta(AR) sigmoid, h_stop(theta) per AR, mu_b(h, Fr) map "
                     "(sections [calibration] [material] [calibration_report] [output])");
  auto o = std::make_shared<SceneOptions>();
  o->add(*cmd);
  cmd->callback([&run, o] { run = [o] { return runCalibration(*o); }; });
}

}  // namespace granflow::cli
