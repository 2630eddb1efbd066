// granflow dem: fill the periodic rough chute by pluviation, (optionally) accelerate at 60 deg,
// tilt to theta and run; a time series of kinetic energy, mean velocity and thickness,
// particle snapshots (H5MD-like, with an XDMF sidecar for ParaView) and checkpoints from which
// `--resume` continues bit for bit (same thread count). The run itself is app::runDemScene.
#include <iostream>

#include "Commands.hpp"
#include "granflow/app/DemRun.hpp"
#include "granflow/app/CommandLog.hpp"

namespace granflow::cli {
namespace {

struct DemOptions : SceneOptions {
  bool resume = false;
};

int runDem(const DemOptions& o) {
  const app::Scene scene = app::Scene::load(o.scene, app::demSections(), o.overrides);
  app::CommandLog log(std::cout, std::cerr);
  app::runDemScene(scene, o.resume, log.runIo(commandLine(), scene.resolvedToml()));
  return 0;
}

}  // namespace

void addDemCommand(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("dem", "DEM of spheres on the periodic rough incline: pluviation, acceleration, "
                                        "flow at theta; snapshots and checkpoints (sections [chute] [contact] [output])");
  auto o = std::make_shared<DemOptions>();
  o->add(*cmd);
  cmd->add_flag("--resume", o->resume, "continue from the newest valid checkpoint in <output.dir>/checkpoints (same scene)");
  cmd->callback([&run, o] { run = [o] { return runDem(*o); }; });
}

}  // namespace granflow::cli
