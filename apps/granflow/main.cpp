// granflow: DEM calibration of shape-dependent flow rules and shallow granular runout.
#include <iostream>

#include "Commands.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/Interrupt.hpp"
#include "granflow/app/Progress.hpp"
#include "granflow/app/Version.hpp"
#include "granflow/flowrule/Error.hpp"

namespace granflow::cli {
namespace {
std::string g_commandLine;
}

std::string commandLine() { return g_commandLine; }

void SceneOptions::add(CLI::App& cmd) {
  cmd.add_option("scene", scene, "scene file (TOML); omitted: every key at its default")
      ->check(CLI::ExistingFile);
  cmd.add_option("--set", overrides,
                 "override a scene key, e.g. --set material.mu=0.35 (repeatable; units as in "
                 "`granflow keys`)")
      ->type_name("SECTION.KEY=VALUE");
}

}  // namespace granflow::cli

int main(int argc, char** argv) {
  using namespace granflow;
  for (int i = 0; i < argc; ++i) cli::g_commandLine += (i ? " " : "") + std::string(argv[i]);

  CLI::App app{"granflow: from DEM of elongated particles to avalanche runout.\n"
               "Units: lengths in particle diameters d, velocities in sqrt(g d), angles in "
               "degrees, unless an option says otherwise."};
  app.set_version_flag("--version", std::string("granflow ") + app::codeVersion());
  app.require_subcommand(1);
  double progressSeconds = app::progressInterval();
  app.add_option("--progress-interval", progressSeconds,
                 "seconds of wall time between progress lines when standard error is not a terminal (a batch log); "
                 "on a terminal the line is redrawn in place")
      ->check(CLI::Range(0.01, 1e6))
      ->capture_default_str();
  cli::Runner run;
  cli::addBenchCommand(app, run);
  cli::addCalibrationCommand(app, run);
  cli::addCampaignCommand(app, run);
  cli::addCompareCommand(app, run);
  cli::addDemCommand(app, run);
  cli::addFitCommand(app, run);
  cli::addHstopCommand(app, run);
  cli::addSteadyCommand(app, run);
  cli::addFrictionCommand(app, run);
  cli::addKeysCommand(app, run);
  cli::addLayoutsCommand(app, run);
  cli::addRunoutCommand(app, run);
  cli::addSynthCommand(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : app::kExitInputError;
  }
  app::setProgressInterval(progressSeconds);
  app::installInterruptHandlers();
  try {
    return run ? run() : 0;
  } catch (const app::Interrupted& e) {
    std::cerr << "granflow: " << e.what() << "\n";
    return app::kExitInterrupted;
  } catch (const app::InputError& e) {
    std::cerr << "granflow: error: " << e.what() << "\n";
  } catch (const flowrule::FlowruleError& e) {
    std::cerr << "granflow: error: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "granflow: internal error: " << e.what() << "\n";
  }
  return app::kExitInputError;
}
