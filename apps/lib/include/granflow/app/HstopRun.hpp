#pragma once
// One `granflow hstop` run as a library call, shared by the command and the campaign: from the
// scene (sections hstopSections()) pluviate the chute (or resume the bisection from the run's
// checkpoints), bisect the stopping angle with checkpoints, and write hstop.csv, hstop.h5 and
// hstop_trials.csv into [output] dir. Layout: docs/dem-output.md.
#include <string>
#include <vector>

#include "granflow/app/RunIo.hpp"
#include "granflow/app/Scene.hpp"
#include "granflow/dem/ChuteProtocols.hpp"

namespace granflow::app {

/// The scene sections an h_stop run reads.
const std::vector<std::string>& hstopSections();

struct HstopRunSummary {
  dem::HstopResult result;
  std::size_t particles = 0;
  long costSteps = 0;  ///< engine steps this run paid for: the trials' and the pluviation's
  double threadSeconds = 0.0;  ///< its CPU cost: wall time x threads, summed over its processes
};

/// Runs it and writes its outputs. Throws InputError for bad input, for a run the engine
/// stopped, and for a bracket that does not bracket (naming the key to change; the bisection's
/// checkpoints are then removed, so nothing of it is left behind).
HstopRunSummary runHstopScene(const Scene& scene, bool resume, const RunIo& io);

}  // namespace granflow::app
