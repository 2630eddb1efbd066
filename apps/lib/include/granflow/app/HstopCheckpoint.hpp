#pragma once
// Checkpoints of `granflow hstop` (docs/physics.md §6): the settled bed every trial starts from
// (under /bed, in the engine-state layout), the finished trials, and the trial under way with
// its engine state (/engine), phase, step in phase and series. Same file format as the dem and
// steady checkpoints (DemCheckpoint.hpp), protocol "hstop". Layout: docs/dem-output.md.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

#include "granflow/dem/ChuteProtocols.hpp"
#include "granflow/dem/DemEngine.hpp"

namespace granflow::app {

class RunRecord;

struct HstopCheckpoint {
  std::filesystem::path file;
  std::string scene;  ///< the resolved scene TOML of the run that wrote it
  dem::SettledBed bed;
  dem::HstopProgress progress;
  std::optional<dem::EngineState> underway;  ///< the engine of the trial under way, if one is
  double threadSeconds = 0.0;  ///< the run's CPU cost so far: wall x threads over its processes
};

/// Writes dir/checkpoint_<steps>.h5 atomically (steps: of all trials so far) and keeps the newest `keep`.
std::filesystem::path writeHstopCheckpoint(const std::filesystem::path& dir, const dem::SettledBed& bed,
                                           const dem::HstopProgress& progress, const dem::DemEngine* underway,
                                           const RunRecord& record, int keep = 2);

/// Reads one; throws InputError naming the file and what is wrong (also when another command wrote it).
HstopCheckpoint readHstopCheckpoint(const std::filesystem::path& file);

/// Throws InputError naming the file unless its trials are the bisection's under `spec`: each
/// trial at the angle the ones before it lead to, none after the bracket closed, and the trial
/// under way at the next angle. A tampered checkpoint must not decide (or end) a bisection.
void checkHstopBisection(const HstopCheckpoint& c, const dem::HstopSpec& spec);

}  // namespace granflow::app
