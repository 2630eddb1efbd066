#pragma once
// A one-line progress display for long runs: fraction done, rate and ETA, redrawn at most a
// few times a second, only when the stream is a terminal (logs stay clean).
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace granflow::app {

class Progress {
 public:
  /// `total` in the run's own unit (simulated seconds, steps, runs); `unit` names it.
  Progress(std::string label, double total, std::string unit, std::FILE* stream = stderr);
  /// Reports that `done` of total is finished; `extra` is appended (e.g. "dt=1e-4 s").
  void update(double done, const std::string& extra = "");
  /// Clears the line.
  void finish();
  bool interactive() const { return interactive_; }

 private:
  std::string label_, unit_;
  double total_;
  std::FILE* stream_;
  bool interactive_;
  std::chrono::steady_clock::time_point start_, last_;
  std::optional<double> first_;  // `done` at the first report, when the rate's clock starts
};

/// A progress hook for runs made of named phases (the dem protocols' ProgressHook): a new
/// line per phase, labelled "<prefix><phase>", with the phase's simulated time in tau.
std::function<void(const std::string&, double, double)> phaseProgress(std::string prefix);

}  // namespace granflow::app
