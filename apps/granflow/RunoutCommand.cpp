// granflow runout: one release down a topography to rest, with the shallow solver and a basal
// friction law from the calibration.
#include <iomanip>
#include <iostream>

#include "Commands.hpp"
#include "granflow/app/CommandLog.hpp"
#include "granflow/app/Figures.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/RunCost.hpp"
#include "granflow/app/Runout2D.hpp"
#include "granflow/app/RunoutScenario.hpp"
#include "granflow/app/Scene.hpp"

namespace granflow::cli {
namespace {

int runRunout2D(const app::Scene& scene, const app::RunRecord& record) {
  const app::Runout2DScenario sc = app::buildRunout2DScenario(scene);
  app::CommandLog log(std::cout, std::cerr);
  std::ostream& out = log.out();
  log.open(scene.text("output", "dir"), commandLine(), scene.resolvedToml());
  const auto& g = sc.grid;
  out << "runout (2-D): " << sc.physics.friction->describe() << ", d = " << sc.physics.model.particleDiameter << " m\n"
      << "        " << sc.surface->describe() << "\n"
      << (sc.terrain ? "        release: " + sc.terrain->releaseSource + "\n        path: " + sc.terrain->pathSource + "\n"
                     : std::string())
      << "        " << g.nx << " x " << g.ny << " cells of " << g.dx << " m (" << g.cells() << "), tiles of "
      << sc.active.tileSize << (sc.active.enabled ? " (active set)" : " (whole grid)") << ", "
      << shallow::timeMethodName(sc.physics.time.method) << " at CFL " << sc.physics.time.cfl << "\n"
      << std::setprecision(4) << "        release " << sc.releaseVolume << " m^3 (sum h/cos(theta) dA; sum h dA = "
      << sc.releaseVolumeNormal << " m^3), max thickness " << sc.releaseMaxDepth << " m normal to the bed\n";
  const app::Runout2DResult res = app::runScenario2D(sc, true);
  const auto& s = res.summary;
  const auto& st = res.record.statistics;
  if (!s.atRest || s.lowerBound) log.err() << "granflow: warning: " << app::honestStops2D(res) << "\n";
  out << std::setprecision(4) << "stopped: " << res.record.stopReason << " at t = " << s.stopTime << " s"
      << (s.atRest ? "" : " (NOT AT REST: the mass still moves)") << "\n"
      << "  runout distance (front along the " << (sc.terrain ? "path" : "fall line") << ", horizontal) " << s.runoutDistance << " m"
      << (s.lowerBound ? " (a lower bound: mass left the grid)" : "") << "\n"
      << "  farthest point reached              " << s.reachLength << " m along the path from the top of the release, "
      << s.releaseTopZ - s.reachZ << " m lower\n"
      << "  deposit area                        " << s.depositArea << " m^2\n"
      << "  maximum thickness                   " << s.maxThickness * 1e3 << " mm ("
      << s.maxThickness / sc.physics.model.particleDiameter << " d)\n"
      << "  centre-of-mass travel (horizontal)  " << s.comTravel << " m\n"
      << "  angle of reach (top of release)     " << s.angleOfReachDeg << " deg\n"
      << "  travel angle (centre of mass)       " << s.travelAngleDeg << " deg\n"
      << "  deposit volume                      " << s.depositVolume << " m^3 of " << s.volume << " m^3 released\n"
      << "  volume balance error                " << s.volumeError << "\n"
      << "SUNDIALS (" << shallow::timeMethodName(sc.physics.time.method) << ", ERKStep): " << st.steps << " steps, "
      << st.rhsEvaluations << " RHS evaluations, " << res.record.resizes << " resizes, step " << st.minStep << " .. "
      << st.maxStep << " s; wall time " << res.wallSeconds << " s\n";
  const std::string dir = scene.text("output", "dir");
  app::OutputStage stage(dir);
  app::writeRunout2D(stage, sc, res, record);
  for (const auto& p : stage.commit()) out << "wrote " << p.string() << "\n";
  if (!scene.flag("output", "figures")) return 0;
  if (sc.terrain) {
    if (app::drawFigure("terrain_figures.py", {dir}, log.err())) out << "figures: " << dir << "/hazard_maps.png, path_profile.png\n";
  } else if (app::drawFigure("runout2d_figures.py", {dir}, log.err())) {
    out << "figures: " << dir << "/peak_depth.png, thalweg.png\n";
  }
  return 0;
}

int runRunout(const SceneOptions& o) {
  const app::Scene scene = app::Scene::load(o.scene, app::RunoutScenario::sections(), o.overrides);
  const app::RunRecord record(commandLine(), scene.resolvedToml());
  if (app::isRunout2D(scene)) return runRunout2D(scene, record);
  const app::RunoutScenario sc = app::buildRunoutScenario(scene);
  app::CommandLog log(std::cout, std::cerr);
  std::ostream& out = log.out();
  log.open(scene.text("output", "dir"), commandLine(), scene.resolvedToml());
  out << "runout: " << sc.friction->describe() << ", d = " << sc.model.particleDiameter << " m\n"
            << "        " << sc.mesh.cells << " cells of " << sc.mesh.ds << " m, "
            << shallow::timeMethodName(sc.time.method) << " at CFL " << sc.time.cfl << "\n";
  if (sc.cost.cells * sc.cost.steps > app::kReportRunoutCellSteps) out << "        " << app::costLine(sc.cost) << "\n";
  const app::RunoutResult res = app::runScenario(sc, true);
  const auto& s = res.summary;
  const auto& st = res.record.statistics;
  if (!s.atRest || s.lowerBound) log.err() << "granflow: warning: " << app::honestStops(res) << "\n";
  out << std::setprecision(4) << "stopped: " << res.record.stopReason << " at t = " << s.stopTime << " s"
            << (s.atRest ? "" : " (NOT AT REST: the mass still moves)") << "\n"
            << "  runout distance (front, horizontal) " << s.runoutDistance << " m" << (s.lowerBound ? " (a lower bound: mass left the mesh)" : "")
            << (s.atRest ? "" : " (still moving)") << "\n"
            << "  deposit length                      " << s.depositLength << " m\n"
            << "  maximum thickness                   " << s.maxThickness * 1e3 << " mm ("
            << s.maxThickness / sc.model.particleDiameter << " d)\n"
            << "  centre-of-mass travel (horizontal)  " << s.comTravel << " m\n"
            << "  angle of reach                      " << s.angleOfReachDeg << " deg\n"
            << "  volume balance error                " << s.volumeError << "\n";
  if (s.lowerBound)
    out << "  volume out of the mesh               " << 100.0 * s.outflowFraction << " % of the release, through the "
              << res.record.outflowThrough << " end, from t = " << res.record.outflowStart << " s\n";
  if (!s.atRest)
    out << "  at t_end_s                          max speed " << s.finalMaxSpeed << " m/s, kinetic energy "
              << s.finalKineticFraction << " of its peak\n";
  out << "SUNDIALS (" << shallow::timeMethodName(sc.time.method) << "): " << st.steps << " steps, " << st.rhsEvaluations
      << " RHS evaluations";
  if (st.implicitRhsEvaluations) out << " (+" << st.implicitRhsEvaluations << " implicit)";
  if (st.nonlinearIterations) out << ", " << st.nonlinearIterations << " Newton, " << st.linearIterations << " GMRES iterations";
  if (st.errorTestFailures) out << ", " << st.errorTestFailures << " error-test failures";
  out << ", step " << st.minStep << " .. " << st.maxStep << " s; wall time " << res.wallSeconds << " s\n";
  const std::string dir = scene.text("output", "dir");
  app::OutputStage stage(dir);
  app::writeRunout(stage, sc, res, record);
  for (const auto& p : stage.commit()) out << "wrote " << p.string() << "\n";
  if (scene.flag("output", "figures") && app::drawFigure("runout_figures.py", {dir}, log.err()))
    out << "figures: " << dir << "/snapshots.png, deposit.png, envelopes.png\n";
  return 0;
}

}  // namespace

void addRunoutCommand(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand(
      "runout", "run a release down a topography to rest with the shallow solver (sections [topography] "
                "[release] [material] [calibration] [model] [numerics] [run] [output]; SI units)");
  auto o = std::make_shared<SceneOptions>();
  o->add(*cmd);
  cmd->callback([&run, o] { run = [o] { return runRunout(*o); }; });
}

}  // namespace granflow::cli
