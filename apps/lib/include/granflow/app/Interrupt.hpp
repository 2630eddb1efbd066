#pragma once
// SIGINT, SIGTERM and SIGUSR1 (what a batch system sends before a time limit, e.g. SLURM's
// --signal=USR1@600) stop a run cleanly: the handler only sets a flag; the run stops at its next
// sample (a fraction of a tau for DEM, a step for runout), a DEM run writes a checkpoint there
// when it checkpoints, nothing half written is left, and granflow exits with kExitInterrupted.
// A second signal of the same kind ends the process at once (the default action), unless it comes
// within 1 s of the first: that is the same request delivered twice (`timeout` and batch systems
// signal the process, then its process group).
#include <filesystem>
#include <stdexcept>
#include <string>

#include "granflow/dem/ChuteProtocols.hpp"

namespace granflow::app {

/// Exit status of a run stopped by a signal: resumable with --resume where it checkpoints
/// (sysexits' EX_TEMPFAIL: "try again later").
inline constexpr int kExitInterrupted = 75;

/// Installs the handlers (main() does, once).
void installInterruptHandlers();

/// The signal that asked the run to stop (0: none).
int interruptSignal();
/// Asks the run to stop, as the signal handler does (tests).
void requestInterrupt(int signal);

/// Thrown at the first sample after the signal; the message says what was kept.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& what) : std::runtime_error(what) {}
};

/// "SIGTERM" for SIGTERM, etc.
std::string signalName(int signal);

/// Throws Interrupted if a signal asked the run to stop; `kept` says what the run left
/// ("a checkpoint at t = ... in ...", or that nothing resumable was kept).
void throwIfInterrupted(const std::string& kept);

/// In a DEM run's sample hook: a checkpoint is wanted when its interval has come, or when a
/// signal asks the run to stop and the run checkpoints at all (checkpointEvery > 0).
bool checkpointWanted(bool intervalDue, long checkpointEvery);
/// After it: a signal stops the run here, at simulated time tau, saying what it kept: `written`,
/// the checkpoint just written, or none (empty: its checkpoints are off).
void stopIfInterrupted(double tau, const std::filesystem::path& written);

/// A DEM progress hook that also stops a phase that has no sample hook to do it (the steady and
/// h_stop pluviations): at the second report after a signal, so that a sample hook, which runs
/// after the first, can write its checkpoint first.
dem::ProgressHook interruptible(dem::ProgressHook display);

}  // namespace granflow::app
