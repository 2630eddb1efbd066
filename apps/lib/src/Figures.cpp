#include "granflow/app/Figures.hpp"

#include <cstdlib>
#include <sys/wait.h>
#include <unistd.h>

namespace granflow::app {
namespace {

int run(const std::vector<std::string>& argv, bool silent) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::setenv("MPLBACKEND", "Agg", 1);
    if (silent) {
      std::FILE* devnull = std::freopen("/dev/null", "w", stderr);
      (void)devnull;
    }
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string figurePython() {
  if (const char* p = std::getenv("GRANFLOW_PYTHON"); p && *p) return p;
  return GRANFLOW_PYTHON_DEFAULT;
}

std::filesystem::path figureScriptsDir() {
  if (const char* p = std::getenv("GRANFLOW_SCRIPTS_DIR"); p && *p) return p;
  return GRANFLOW_FIGURE_SCRIPTS_DIR;
}

bool drawFigure(const std::string& script, const std::vector<std::string>& args, std::ostream& warn) {
  static int available = -1;  // matplotlib checked once per process
  const std::string python = figurePython();
  if (available < 0) available = run({python, "-c", "import matplotlib"}, true) == 0 ? 1 : 0;
  if (!available) {
    warn << "warning: no figures: " << python
         << " cannot import matplotlib (apt-get install python3-matplotlib, or set "
            "GRANFLOW_PYTHON); the data files are written\n";
    return false;
  }
  const auto path = figureScriptsDir() / script;
  if (!std::filesystem::exists(path)) {
    warn << "warning: no figures: " << path.string() << " is missing (set GRANFLOW_SCRIPTS_DIR)\n";
    return false;
  }
  std::vector<std::string> argv{python, path.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  if (run(argv, false) != 0) {
    warn << "warning: figure script " << script << " failed; the data files are written\n";
    return false;
  }
  return true;
}

}  // namespace granflow::app
