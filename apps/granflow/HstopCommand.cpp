// granflow hstop: one point of the h_stop curve (docs/physics.md §2). Fill the chute to H by
// pluviation, then for each trial angle accelerate at 60 deg, drop to theta and classify
// flowing / stopped; bisect. Writes a row of the h_stop contract (hstop.csv, hstop.h5) that
// `granflow fit` reads, and every trial. The run itself is app::runHstopScene.
#include <iostream>

#include "Commands.hpp"
#include "granflow/app/HstopRun.hpp"
#include "granflow/app/CommandLog.hpp"

namespace granflow::cli {
namespace {

struct HstopOptions : SceneOptions {
  bool resume = false;
};

int runHstop(const HstopOptions& o) {
  const app::Scene scene = app::Scene::load(o.scene, app::hstopSections(), o.overrides);
  app::CommandLog log(std::cout, std::cerr);
  app::runHstopScene(scene, o.resume, log.runIo(commandLine(), scene.resolvedToml()));
  return 0;
}

}  // namespace

void addHstopCommand(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("hstop", "one h_stop point from DEM: pluviation to H, 60 deg acceleration, bisection of "
                                          "the stopping angle (sections [chute] [contact] [hstop] [output])");
  auto o = std::make_shared<HstopOptions>();
  o->add(*cmd);
  cmd->add_flag("--resume", o->resume,
                "continue from the newest valid checkpoint in <output.dir>/checkpoints (same scene): the finished trials are kept, "
                "the one under way continues");
  cmd->callback([&run, o] { run = [o] { return runHstop(*o); }; });
}

}  // namespace granflow::cli
