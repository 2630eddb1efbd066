// granflow steady: one steady chute flow (docs/physics.md §2). Fill to H, run at theta until u
// and h pass the steady-state test, then average them with block-averaged errors (and, if the
// scene asks, the layer profiles). Writes a row of the steady-flow contract (steady.csv,
// steady.h5) only for a steady run; a run that stops or never settles is reported, its time
// series written, and nothing is averaged. The run itself is app::runSteadyScene.
#include <iostream>

#include "Commands.hpp"
#include "granflow/app/CommandLog.hpp"
#include "granflow/app/SteadyRun.hpp"

namespace granflow::cli {
namespace {

struct SteadyOptions : SceneOptions {
  app::SteadyRunOptions run;
};

int runSteady(const SteadyOptions& o) {
  const app::Scene scene = app::Scene::load(o.scene, app::steadySections(), o.overrides);
  app::CommandLog log(std::cout, std::cerr);
  app::runSteadyScene(scene, o.run, log.runIo(commandLine(), scene.resolvedToml()));
  return 0;
}

}  // namespace

void addSteadyCommand(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("steady", "one steady chute flow from DEM: steady-state detection, time averages of u and h with "
                                           "block-averaged errors, optional profiles (sections [chute] [contact] [steady] "
                                           "[observables] [output])");
  auto o = std::make_shared<SteadyOptions>();
  o->add(*cmd);
  auto* resume = cmd->add_flag("--resume", o->run.resume, "continue from the newest valid checkpoint in <output.dir>/checkpoints (same scene)");
  cmd->add_option("--from", o->run.from,
                  "warm start: begin at theta from the particles, velocities and contacts of a granflow dem or steady checkpoint "
                  "(a file, or a checkpoints directory for its newest) of the same chute, instead of a fresh pluviation")
      ->check(CLI::ExistingPath)
      ->excludes(resume);
  cmd->callback([&run, o] { run = [o] { return runSteady(*o); }; });
}

}  // namespace granflow::cli
