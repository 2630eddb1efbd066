#include "granflow/app/Figures.hpp"

#include <cstdlib>

#include "granflow/app/Subprocess.hpp"

namespace granflow::app {

std::string figurePython() {
  if (const char* p = std::getenv("GRANFLOW_PYTHON"); p && *p) return p;
  return GRANFLOW_PYTHON_DEFAULT;
}

std::filesystem::path figureScriptsDir() {
  if (const char* p = std::getenv("GRANFLOW_SCRIPTS_DIR"); p && *p) return p;
  return GRANFLOW_FIGURE_SCRIPTS_DIR;
}

double figureTimeoutSeconds() {
  if (const char* p = std::getenv("GRANFLOW_FIGURE_TIMEOUT"); p && *p) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end && *end == '\0' && v > 0.0 && v < 1e7) return v;
  }
  return 300.0;  // the campaign figures of 387 runs take seconds; minutes means a hung backend
}

namespace {
// scripts/figures/figlib.py exits with this status when the interpreter lacks matplotlib or
// numpy; every figure script imports it first.
constexpr int kMissingLibraries = 3;
}  // namespace

bool drawFigure(const std::string& script, const std::vector<std::string>& args, std::ostream& warn) {
  // Known after the first script: a second interpreter start only to check the import would
  // cost a third of a second on every command that draws.
  static bool available = true;
  const std::string python = figurePython();
  auto warnMissing = [&] {
    warn << "warning: no figures: " << python
         << " cannot import matplotlib or numpy (apt-get install python3-matplotlib, or set "
            "GRANFLOW_PYTHON); the data files are written\n";
  };
  if (!available) {
    warnMissing();
    return false;
  }
  const auto path = figureScriptsDir() / script;
  if (!std::filesystem::exists(path)) {
    warn << "warning: no figures: " << path.string() << " is missing (set GRANFLOW_SCRIPTS_DIR)\n";
    return false;
  }
  std::vector<std::string> argv{python, path.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const double timeout = figureTimeoutSeconds();
  const int status = runProcess(argv, {{{"MPLBACKEND", "Agg"}}, false, false, "", timeout});
  if (status == kProcessTimedOut) {
    warn << "warning: figure script " << script << " did not finish within " << timeout
         << " s and was abandoned (GRANFLOW_FIGURE_TIMEOUT sets the limit); the data files are written\n";
    return false;
  }
  if (status == kMissingLibraries || status == 127) {  // 127: no such interpreter
    available = false;
    warnMissing();
    return false;
  }
  if (status != 0) {
    warn << "warning: figure script " << script << " failed; the data files are written\n";
    return false;
  }
  return true;
}

}  // namespace granflow::app
