#pragma once
// Where a run's messages go. A command prints to the terminal; a campaign worker sends each
// run's report to that run's log and keeps the terminal for its own progress lines.
#include <functional>
#include <ostream>
#include <string>

#include "granflow/dem/ChuteProtocols.hpp"

namespace granflow::app {

struct RunIo {
  std::ostream& out;  ///< the report: what is run, the results, the files written
  std::ostream& err;  ///< warnings and unusable checkpoints
  /// Phase progress (Progress.hpp's phaseProgress); empty: none.
  dem::ProgressHook progress;
  std::string command;  ///< recorded in every output as the command that made it
  /// Called once the run has validated and is about to write into its output directory: a
  /// command opens its log.txt there (CommandLog). Empty: no log (a campaign run has its own).
  std::function<void(const std::string& dir)> started;
};

}  // namespace granflow::app
