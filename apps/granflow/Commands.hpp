#pragma once
// Each subcommand registers its options on the CLI11 app and sets `run` when chosen.
// Commands throw (InputError, FlowruleError); main() turns that into a message and exit 2.
#include <CLI/CLI.hpp>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace granflow::cli {

using Runner = std::function<int()>;

/// The command line as one string, for the run record.
std::string commandLine();

void addBenchCommand(CLI::App& app, Runner& run);
/// granflow bench shallow's 2-D section (BenchShallow2D.cpp).
int runBenchShallow2D(const std::string& out, bool quick);
void addBenchDem(CLI::App& bench, Runner& run);
void addBenchSteady(CLI::App& bench, Runner& run);
void addCalibrationCommand(CLI::App& app, Runner& run);
void addCampaignCommand(CLI::App& app, Runner& run);
void addCompareCommand(CLI::App& app, Runner& run);
void addDemCommand(CLI::App& app, Runner& run);
void addFitCommand(CLI::App& app, Runner& run);
void addHstopCommand(CLI::App& app, Runner& run);
void addSteadyCommand(CLI::App& app, Runner& run);
void addFrictionCommand(CLI::App& app, Runner& run);
void addKeysCommand(CLI::App& app, Runner& run);
void addLayoutsCommand(CLI::App& app, Runner& run);
void addRunoutCommand(CLI::App& app, Runner& run);
void addSynthCommand(CLI::App& app, Runner& run);


/// Options every scene-driven command takes: SCENE (optional) and repeated --set.
struct SceneOptions {
  std::string scene;
  std::vector<std::string> overrides;
  void add(CLI::App& cmd);
};

}  // namespace granflow::cli
