#pragma once
// Checkpoints of `granflow steady` (docs/physics.md §6): the engine's complete state (as in a
// `granflow dem` checkpoint, DemCheckpoint.hpp) and the steady protocol's progress: phase,
// step in phase, the time series, the steady time, the error marks, the profile sums and the
// orientation samples of the averaging window so far. Same file format, protocol "steady".
// Layout: docs/dem-output.md.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

#include "granflow/dem/ChuteProtocols.hpp"
#include "granflow/dem/DemEngine.hpp"

namespace granflow::app {

class RunRecord;

struct SteadyCheckpoint {
  std::filesystem::path file;
  std::string scene;      ///< the resolved scene TOML of the run that wrote it
  std::string warmStart;  ///< the checkpoint the run was warm-started from ("" for a fresh run)
  dem::EngineState state;
  dem::SteadyProgress progress;
  double threadSeconds = 0.0;  ///< the run's CPU cost so far: wall x threads over its processes
};

/// Writes dir/checkpoint_<steps>.h5 atomically and removes all but the newest `keep`.
std::filesystem::path writeSteadyCheckpoint(const std::filesystem::path& dir, const dem::EngineState& state,
                                            const dem::SteadyProgress& progress, const RunRecord& record,
                                            const std::string& warmStart, int keep = 2);

/// Reads one; throws InputError naming the file and what is wrong (also when another command wrote it).
SteadyCheckpoint readSteadyCheckpoint(const std::filesystem::path& file);

}  // namespace granflow::app
