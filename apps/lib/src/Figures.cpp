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

bool drawFigure(const std::string& script, const std::vector<std::string>& args, std::ostream& warn) {
  static int available = -1;  // matplotlib checked once per process
  const std::string python = figurePython();
  if (available < 0) available = runProcess({python, "-c", "import matplotlib"}, {{{"MPLBACKEND", "Agg"}}, true, false, ""}) == 0 ? 1 : 0;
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
  if (runProcess(argv, {{{"MPLBACKEND", "Agg"}}, false, false, ""}) != 0) {
    warn << "warning: figure script " << script << " failed; the data files are written\n";
    return false;
  }
  return true;
}

}  // namespace granflow::app
