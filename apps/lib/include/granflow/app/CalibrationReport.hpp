#pragma once
// `granflow calibration` as a library call: draw a calibration (the embedded paper Table 2 +
// refitted Eq. 4 by default): a summary table, the beta(AR) sigmoid, the Eq. 1 h_stop(theta)
// curves per AR and a mu_b(h, Fr) map of the scene's friction law, into [output] dir.
#include <string>
#include <vector>

#include "granflow/app/RunIo.hpp"
#include "granflow/app/Scene.hpp"

namespace granflow::app {

const std::vector<std::string>& calibrationReportSections();
void runCalibrationReport(const Scene& scene, const RunIo& io);

}  // namespace granflow::app
