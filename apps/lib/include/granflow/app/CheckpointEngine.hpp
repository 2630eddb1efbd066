#pragma once
// An engine on any granflow DEM checkpoint's state, built as its run would have built it on
// resuming: the chute, contact law and dt of the scene the checkpoint records, and the gravity
// of the phase it was in (dem: pluviation, acceleration or flow; steady: acceleration, approach
// or averaging; h_stop: the trial under way's acceleration or its angle). Stepping it continues
// the run's trajectory bit for bit. For timing any state (`granflow bench dem --from`).
#include <filesystem>
#include <memory>
#include <string>

#include "granflow/dem/Chute.hpp"
#include "granflow/dem/DemEngine.hpp"

namespace granflow::app {

struct CheckpointEngine {
  std::filesystem::path file;
  std::string protocol;  ///< the command that wrote it: dem, steady or hstop
  std::string where;     ///< its phase, for reports: "steady run: approach at 25 deg"
  double settledH = 0.0; ///< H of the settled bed the run started from, in d
  double thetaDeg = 0.0; ///< the slope of that phase
  dem::Chute chute;      ///< rebuilt from the recorded scene (the base and the particle sizes)
  std::unique_ptr<dem::DemEngine> engine;
};

/// Opens `file` (a checkpoint, or a directory: its newest usable checkpoint); InputError naming
/// the file and what is wrong, also for an h_stop checkpoint with no trial under way (its only
/// state is the bed at rest) and for a scene whose chute does not match the saved particles.
CheckpointEngine continueCheckpoint(const std::filesystem::path& file);

}  // namespace granflow::app
