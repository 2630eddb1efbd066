#pragma once
// Runs another program (the figure scripts' python, LAMMPS for benchmark comparisons) and
// waits for it. fork + execvp: no shell, so arguments need no quoting.
#include <string>
#include <utility>
#include <vector>

namespace granflow::app {

struct ProcessOptions {
  std::vector<std::pair<std::string, std::string>> env;  ///< set in the child only
  bool silenceStderr = false;
  bool silenceStdout = false;
  std::string workingDirectory;  ///< empty: the caller's
  double timeoutSeconds = 0.0;   ///< > 0: the child (and what it started) is killed after this long
};

/// Returned by runProcess for a child killed at its timeout.
inline constexpr int kProcessTimedOut = -2;

/// Exit status of argv[0] run with argv (searched on PATH); -1 if it could not be started or
/// did not exit normally, 127 if it was not found, kProcessTimedOut if it ran past its timeout.
int runProcess(const std::vector<std::string>& argv, const ProcessOptions& options = {});

/// `program` is an executable file on PATH (or a path to one).
bool onPath(const std::string& program);

}  // namespace granflow::app
