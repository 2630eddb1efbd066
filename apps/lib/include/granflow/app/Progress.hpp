#pragma once
// How long runs report, one mechanism for every command. On a terminal: one line redrawn a few
// times a second. Anywhere else (a batch job's log, a pipe, a campaign run's log.txt): a full,
// time-stamped line every progressInterval() seconds of wall time (30 by default; the global
// option `granflow --progress-interval S`), as LAMMPS' thermo lines: what is running, how far
// (simulated time, runs), the rate, the ETA and the key observables.
#include <chrono>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>

#include "granflow/dem/ChuteProtocols.hpp"

namespace granflow::app {

/// Seconds of wall time between two progress lines when the stream is not a terminal.
double progressInterval();
void setProgressInterval(double seconds);

/// Is standard error a terminal (progress redrawn in place)?
bool stderrIsTerminal();

class Progress {
 public:
  /// `total` in the run's own unit (simulated seconds, tau, runs); `unit` names it. `interactive`:
  /// redraw in place (a terminal) or print a line every progressInterval() (a log).
  Progress(std::string label, double total, std::string unit, std::ostream& stream, bool interactive);
  /// On standard error, redrawn when it is a terminal.
  Progress(std::string label, double total, std::string unit);
  /// Reports that `done` of total is finished; `extra` is appended (the observables).
  void update(double done, const std::string& extra = "");
  /// The same, with the observables' text made only when a line is written (runout reports
  /// after every step).
  void update(double done, const std::function<std::string()>& extra);
  /// Clears the line on a terminal.
  void finish();
  bool interactive() const { return interactive_; }

 private:
  std::string label_, unit_;
  double total_;
  std::ostream& stream_;
  bool interactive_;
  std::chrono::steady_clock::time_point start_, last_, lastLog_;
  std::optional<double> first_;  // `done` at the first report, when the rate's clock starts
};

/// A progress hook for DEM runs made of named phases: a new line per phase, labelled
/// "<prefix><phase>", in tau, with u, h and KE per particle. On standard error by default.
dem::ProgressHook phaseProgress(std::string prefix);
dem::ProgressHook phaseProgress(std::string prefix, std::ostream& stream, bool interactive);

}  // namespace granflow::app
