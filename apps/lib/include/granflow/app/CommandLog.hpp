#pragma once
// A command's log: its report goes to the terminal and, once the scene has validated and the
// run is about to write its outputs, to <output.dir>/log.txt as well (appended to on --resume),
// after a header with the time, the code version, the command line and the resolved scene. What
// was reported before the log opened is written into it first; from then on the progress lines
// (Progress.hpp) are also written there, one every progressInterval(), whatever the terminal shows.
// A run that fails and leaves nothing else behind takes its new log (and the directory it made)
// away with it: a failed run writes nothing.
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>

#include "granflow/app/RunIo.hpp"

namespace granflow::app {

class CommandLog {
 public:
  CommandLog(std::ostream& terminalOut, std::ostream& terminalErr);
  ~CommandLog();
  CommandLog(const CommandLog&) = delete;
  CommandLog& operator=(const CommandLog&) = delete;

  /// The report and the warnings: the terminal's streams, and the log once open.
  std::ostream& out() { return out_; }
  std::ostream& err() { return err_; }
  /// Opens <dir>/log.txt (creating dir). `progress`: mirror every progress line into it (off
  /// for a campaign, whose runs keep their own logs).
  void open(const std::filesystem::path& dir, const std::string& command, const std::string& resolvedScene, bool progress = true);
  bool isOpen() const { return file_.is_open(); }
  /// The RunIo of a DEM command (dem, steady, hstop): these streams, the phase progress on
  /// standard error, and this log opened in the run's directory once the run has validated.
  RunIo runIo(const std::string& command, const std::string& resolvedScene);

 private:
  class Tee;
  std::ofstream file_;
  std::filesystem::path dir_;
  bool createdLog_ = false, createdDir_ = false;
  std::ostringstream early_;  // what was reported before open()
  std::unique_ptr<Tee> outBuf_, errBuf_;
  std::ostream out_, err_;
};

/// Does an open command log take progress lines?
bool progressLogOpen();
/// Writes a progress line into the open command log, if there is one (Progress does, every
/// progressInterval()); false when no log takes progress lines.
bool writeProgressLog(const std::string& line);

}  // namespace granflow::app
