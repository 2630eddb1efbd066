#pragma once
// Checkpoints of a DEM run (docs/physics.md §6): separate HDF5 files carrying the engine's
// complete state (particles with forces, neighbour pairs with their tangential springs, the
// Verlet reference positions, wall springs, the clock) and the run's own progress (phase,
// step in phase, time series and snapshots so far), the scene, the code version, a format
// version and an end marker. Written to a temporary name and renamed; the last `keep` kept.
// Layout: docs/dem-output.md.
#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "granflow/app/InputError.hpp"
#include "granflow/dem/ChuteRun.hpp"
#include "granflow/dem/DemEngine.hpp"

namespace granflow::app {

class RunRecord;
class Hdf5Writer;
class Hdf5Reader;

/// 2: the run's progress as named attributes of /run and the settled H at the root (1: positional
/// arrays; refused, because granflow dem's pluviation now samples at the rest test's cadence and
/// would not continue such a run bit for bit).
inline constexpr int kDemCheckpointVersion = 3;  // 3: /engine/particles/origin (the renumbering)

/// One particle snapshot (H5MD-like layout in dem.h5: /particles/all/<field>/value [S, N, 3]).
struct DemSnapshot {
  double time = 0.0;
  long step = 0;
  std::vector<double> position, velocity, omega;  ///< N x 3, row-major
  std::vector<double> orientation;                 ///< N x 4 (w, x, y, z) of each sphere's body; rods only
};

/// Where a `granflow dem` run is, beyond the engine: the chute sequence's progress and the snapshots.
struct DemRunProgress {
  dem::ChuteRunProgress chute;
  std::vector<DemSnapshot> snapshots;
};

struct DemCheckpoint {
  std::filesystem::path file;
  dem::EngineState state;
  DemRunProgress progress;
  std::string scene;  ///< the resolved scene TOML of the run that wrote it
};

/// What every checkpoint holds, whichever command wrote it ("protocol": dem or steady).
struct CheckpointFile {
  std::filesystem::path file;
  std::string scene;     ///< the resolved scene TOML of the run that wrote it
  std::string protocol;  ///< the command that wrote it
  double settledH = 0.0; ///< H = 2<z> of the settled bed the run started from (0: still settling)
  /// The engine state, or for an h_stop checkpoint the settled bed at rest that every trial
  /// starts from: its particles and bodies only, no contacts (start a new engine from them).
  dem::EngineState state;
  bool bedOnly = false;
};

/// Opens any granflow checkpoint and reads its engine state; throws InputError naming the file
/// and what is wrong (not HDF5, truncated, no end marker, wrong format or version, inconsistent sizes).
CheckpointFile openCheckpoint(const std::filesystem::path& file);
/// The engine state under the group `root` (layout: docs/dem-output.md).
void writeEngineState(Hdf5Writer& h5, const dem::EngineState& state, const std::string& root = "/engine");
dem::EngineState readEngineState(const Hdf5Reader& h5, const std::string& root = "/engine");

/// Writes dir/checkpoint_<steps>.h5 atomically (temporary name, then rename): the run record,
/// format, version, protocol and settled H, then whatever `writeRun` writes (the engine state
/// and the run's own progress), then the end marker; removes all but the newest `keep`.
std::filesystem::path writeCheckpointFile(const std::filesystem::path& dir, long steps, const RunRecord& record,
                                          const std::string& protocol, double settledH,
                                          const std::function<void(Hdf5Writer&)>& writeRun, int keep = 2);

/// The run's progress scalars as named attributes of /run (format 2).
void writeRunAttributes(Hdf5Writer& h5, const std::vector<std::pair<std::string, double>>& values);
/// One of them; InputError naming the file when it is missing or not finite.
double runAttribute(const Hdf5Reader& h5, const std::string& name);
/// The run's thread-seconds so far ('thread_s'). Checkpoints written before granflow recorded
/// it (2026-12-25) give wall_s x the threads their record names (a campaign could not change them).
double runThreadSeconds(const Hdf5Reader& h5, double wallSeconds);
/// The same, required to be a whole number in [lo, hi].
long runCount(const Hdf5Reader& h5, const std::string& name, double lo, double hi);

/// checkpoint_<steps>.h5 files in dir, the newest (most steps) first; empty when dir is not a directory.
/// A fresh run (no --resume) must not overwrite, or on failure delete, the checkpoints of an
/// earlier run in its directory: InputError naming them and the ways on.
void refuseEarlierCheckpoints(const std::filesystem::path& checkpointDir);

std::vector<std::filesystem::path> checkpointsNewestFirst(const std::filesystem::path& dir);

/// A checkpoint file, or for a directory its newest usable checkpoint (each unusable newer one
/// reported on `messages`); InputError naming the path when the file does not exist or the
/// directory holds none.
CheckpointFile openCheckpointOrNewest(const std::filesystem::path& path, std::ostream& messages);

/// The newest checkpoint in dir that `read` accepts; each unusable newer one is reported on
/// `messages` with the reason. Empty when there is none.
template <class C, class Read>
std::optional<C> loadNewest(const std::filesystem::path& dir, std::ostream& messages, Read read) {
  for (const auto& path : checkpointsNewestFirst(dir)) {
    try {
      return read(path);
    } catch (const InputError& e) {
      messages << "checkpoint " << path.string() << " is unusable (" << e.what() << "); trying the previous one\n";
    }
  }
  return std::nullopt;
}

/// For `--resume`: the newest checkpoint in dir that `read` accepts, written with this resolved
/// scene; InputError when there is none (what to run instead) or the scene differs (`hint` says
/// what else to do).
template <class C, class Read>
C checkpointToResume(const std::filesystem::path& dir, const std::string& sceneToml, std::ostream& messages, Read read,
                     const std::string& hint = "", const std::function<bool(const std::string& saved)>& sameScene = {}) {
  // Newest first: the newest readable one with this scene. A newer one that reads but records
  // another scene, while an older one records this one, is damaged (a run never changes its
  // scene between checkpoints): it is reported and passed over.
  std::optional<std::filesystem::path> differing;
  for (const auto& path : checkpointsNewestFirst(dir)) {
    std::optional<C> c;
    try {
      c = read(path);
    } catch (const InputError& e) {
      messages << "checkpoint " << path.string() << " is unusable (" << e.what() << "); trying the previous one\n";
      continue;
    }
    if (sameScene ? sameScene(c->scene) : c->scene == sceneToml) {
      if (differing)
        messages << "checkpoint " << differing->string() << " records another scene than the older " << path.string()
                 << " and this one (damaged?): resuming from the older one\n";
      return std::move(*c);
    }
    if (!differing) differing = path;
  }
  if (differing)
    throw InputError("--resume: the scene differs from the one that wrote " + differing->string() +
                     " (a resumed run must use the same scene and --set values" + hint + ")");
  throw InputError("--resume: no usable checkpoint of this command in " + dir.string() +
                   " (run without --resume to start, with [chute] checkpoint_interval_tau > 0)");
}

/// For extending a run that was not steady by max_tau: do the two resolved scenes differ only in
/// [steady] max_tau, and is the new one (in `now`) the longer?
bool differsOnlyByLongerMaxTau(const std::string& saved, const std::string& now);

DemSnapshot takeSnapshot(const dem::DemEngine& engine);
/// One field of every snapshot, stacked [S, N, 3].
std::vector<double> stacked(const std::vector<DemSnapshot>& snapshots, std::vector<double> DemSnapshot::*field);

/// Writes dir/checkpoint_<steps>.h5 atomically and removes all but the newest `keep`.
std::filesystem::path writeDemCheckpoint(const std::filesystem::path& dir, const dem::EngineState& state,
                                         const DemRunProgress& progress, const RunRecord& record, int keep = 2);

/// Reads one checkpoint; throws InputError naming the file and what is wrong (not HDF5,
/// truncated, no end marker, wrong format or version, inconsistent sizes).
DemCheckpoint readDemCheckpoint(const std::filesystem::path& file);

}  // namespace granflow::app
