#pragma once
// One `granflow dem` run as a library call: the chute sequence (dem::runChute: pluviation,
// acceleration, flow at theta) from the scene (sections demSections()), fresh or resumed from
// the run's checkpoints, with snapshots and checkpoints, and its outputs (timeseries.csv,
// dem.h5 with snapshots, dem.xdmf, figures) in [output] dir. Layout: docs/dem-output.md.
#include <string>
#include <vector>

#include "granflow/app/RunIo.hpp"
#include "granflow/app/Scene.hpp"

namespace granflow::app {

const std::vector<std::string>& demSections();

/// Runs it and writes its outputs; throws InputError for bad input or a run the engine stopped.
void runDemScene(const Scene& scene, bool resume, const RunIo& io);

}  // namespace granflow::app
