#pragma once
// One `granflow steady` run as a library call, shared by the command and the campaign: from
// the scene (sections steadySections()) set up the chute, start fresh, resume from the run's
// checkpoints or warm-start from another run's state, run the steady protocol with
// checkpoints, and write the run's outputs (steady.csv and steady.h5 for a steady run, the time
// series, the error against time, profiles, orientation, figures) into [output] dir.
// Layout: docs/dem-output.md.
#include <filesystem>
#include <string>
#include <vector>

#include "granflow/app/RunIo.hpp"
#include "granflow/app/Scene.hpp"
#include "granflow/dem/ChuteProtocols.hpp"

namespace granflow::app {

struct CheckpointFile;

/// The scene sections a steady run reads.
const std::vector<std::string>& steadySections();

struct SteadyRunOptions {
  bool resume = false;  ///< continue from the newest usable checkpoint in <dir>/checkpoints
  /// With resume: the checkpoints may be of the same scene with a shorter [steady] max_tau (a run
  /// that was not steady by then goes on).
  bool extend = false;
  std::string from;     ///< warm start: a checkpoint file, or a directory for its newest
  /// When set, the final state is written there as a checkpoint (a later run's warm start).
  std::filesystem::path finalStateDir;
};

struct SteadyRunSummary {
  dem::SteadyResult result;
  double settledH = 0.0;
  std::size_t particles = 0;
  long costSteps = 0;     ///< engine steps this run paid for: the protocol's and its pluviation's
  double threadSeconds = 0.0;  ///< its CPU cost: wall time x threads, summed over its processes
  std::string warmStart;  ///< the checkpoint it started from ("" for a fresh start)
};

/// "steady", "stopped" or "not_steady".
const char* steadyStatusName(dem::SteadyStatus status);

/// Runs it and writes its outputs; throws InputError for bad input and for a run the engine
/// stopped (a particle lost, an overlap beyond the limit), naming why.
SteadyRunSummary runSteadyScene(const Scene& scene, const SteadyRunOptions& options, const RunIo& io);

/// A warm start must carry the particles this chute is built with: same count, radii and base
/// (InputError naming what differs, and what may differ).
void requireSameChute(const CheckpointFile& checkpoint, const dem::Chute& chute);

}  // namespace granflow::app
