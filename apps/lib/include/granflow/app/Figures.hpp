#pragma once
// PNG figures through Debian's python3-matplotlib. The C++ side writes the data; a script in
// scripts/figures/ reads it and draws. Where python3 or matplotlib is missing the data stay
// written and a warning says how to get the figures.
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace granflow::app {

/// Runs scripts/figures/<script> with `args`. Returns false (after writing a warning to
/// `warn`) when figures cannot be drawn; throws nothing.
bool drawFigure(const std::string& script, const std::vector<std::string>& args, std::ostream& warn);

/// The python interpreter used: $GRANFLOW_PYTHON, else the one found at configure time.
std::string figurePython();
/// How long a figure script may run before it is abandoned with a warning: GRANFLOW_FIGURE_TIMEOUT
/// (seconds), else 300.
double figureTimeoutSeconds();
/// The figure scripts' directory: $GRANFLOW_SCRIPTS_DIR, else the source tree's scripts/figures.
std::filesystem::path figureScriptsDir();

}  // namespace granflow::app
