// granflow dem: fill the periodic rough chute by pluviation, (optionally) accelerate at 60 deg,
// tilt to theta and run; a time series of kinetic energy, mean velocity and thickness,
// particle snapshots (H5MD-like, with an XDMF sidecar for ParaView) and checkpoints from which
// `--resume` continues bit for bit (same thread count).
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "Commands.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/DemScene.hpp"
#include "granflow/app/DemSnapshots.hpp"
#include "granflow/app/Figures.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/Progress.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/Scene.hpp"
#include "granflow/dem/Chute.hpp"
#include "granflow/dem/DemEngine.hpp"

namespace granflow::cli {
namespace {

struct DemOptions : SceneOptions {
  bool resume = false;
};

struct Phase {
  const char* label;
  double tau;
  std::array<double, 3> gravity;
  bool untilAtRest;
};


int runDem(const DemOptions& o) {
  const app::Scene scene = app::Scene::load(o.scene, {"chute", "contact", "output"}, o.overrides);
  const app::RunRecord record(commandLine(), scene.resolvedToml());
  const dem::ChuteSpec spec = app::chuteSpecFromScene(scene);
  const dem::Chute chute = dem::buildChute(spec);
  dem::DemSettings settings = app::checkedSettings(scene, chute);
  const std::string dir = scene.text("output", "dir");
  const std::filesystem::path checkpointDir = std::filesystem::path(dir) / "checkpoints";

  std::vector<Phase> phases = {{"pluviation", scene.real("chute", "settle_max_tau"), dem::tiltedGravity(0.0), true}};
  if (scene.flag("chute", "accelerate"))
    phases.push_back({"acceleration", scene.real("chute", "accelerate_time_tau"), dem::tiltedGravity(scene.real("chute", "accelerate_angle_deg")), false});
  else
    phases.push_back({"acceleration", 0.0, dem::tiltedGravity(0.0), false});
  phases.push_back({"flow", scene.real("chute", "t_end_tau"), dem::tiltedGravity(scene.real("chute", "theta_deg")), false});

  app::DemRunProgress run;
  std::unique_ptr<dem::DemEngine> engine;
  if (o.resume) {
    auto ckpt = app::checkpointToResume<app::DemCheckpoint>(checkpointDir, scene.resolvedToml(), std::cerr, app::readDemCheckpoint);
    run = std::move(ckpt.progress);
    settings.gravity = phases[static_cast<std::size_t>(run.phase)].gravity;
    engine = std::make_unique<dem::DemEngine>(ckpt.state, settings);
    std::cout << "resuming from " << ckpt.file.string() << ": " << phases[static_cast<std::size_t>(run.phase)].label << ", t = "
              << engine->time() << " tau, step " << engine->steps() << "\n";
  } else {
    settings.gravity = phases[0].gravity;
    engine = dem::startEngine(chute.particles, chute.bodies, settings);
  }
  if (engine->coarseStep())
    std::cerr << "warning: dt = " << settings.dt << " tau is above t_c/35 = " << engine->lightestContactTime() / 35.0
              << " tau of the lightest pair\n";
  const std::size_t n = chute.flowing();
  std::cout << "dem: " << n << (chute.bodies ? " rods" : " spheres") << " on a " << chute.nx << " x " << chute.ny << " base, L = " << chute.box.Lx << " d, W = " << chute.box.Ly
            << " d" << (chute.bodies ? " (" + std::to_string(spec.L).substr(0, 5) + " x " + std::to_string(spec.W).substr(0, 5) + " rod lengths)" : std::string())
            << ", k_n = " << settings.contact.kn << " m g/d, dt = " << settings.dt << " tau\n";

  const long every = std::max(1L, stepsFor(scene.real("chute", "sample_interval_tau"), settings.dt));
  const long snapshotEvery = stepsFor(scene.real("chute", "snapshot_interval_tau"), settings.dt);
  const long checkpointEvery = stepsFor(scene.real("chute", "checkpoint_interval_tau"), settings.dt);
  const auto start = std::chrono::steady_clock::now();
  const long startSteps = engine->steps();
  try {
    for (std::size_t p = static_cast<std::size_t>(run.phase); p < phases.size(); ++p) {
      const Phase& ph = phases[p];
      if (static_cast<int>(p) != run.phase) {  // entering a new phase
        run.phase = static_cast<int>(p);
        run.stepInPhase = 0;
        engine->setGravity(ph.gravity);
      }
      const long total = stepsFor(ph.tau, settings.dt);
      app::Progress progress(ph.label, ph.tau, "tau");
      while (run.stepInPhase < total && !(ph.untilAtRest && run.quiet >= 3)) {
        const long before = engine->steps();
        const long chunk = std::min(every, total - run.stepInPhase);
        engine->run(chunk);
        run.stepInPhase += chunk;
        run.t.push_back(engine->time());
        run.ke.push_back(engine->kineticEnergy() / static_cast<double>(n));
        run.u.push_back(dem::meanVelocity(chute, *engine));
        run.h.push_back(dem::layerThickness(chute, *engine));
        run.phaseOf.push_back(static_cast<double>(p));
        if (ph.untilAtRest) run.quiet = run.ke.back() < 1e-6 ? run.quiet + 1 : 0;
        if (due(before, engine->steps(), snapshotEvery)) run.snapshots.push_back(app::takeSnapshot(*engine));
        if (due(before, engine->steps(), checkpointEvery)) app::writeDemCheckpoint(checkpointDir, engine->state(), run, record);
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::ostringstream extra;
        extra << static_cast<long>(static_cast<double>(engine->steps() - startSteps) / std::max(elapsed, 1e-9)) << " steps/s";
        progress.update(static_cast<double>(run.stepInPhase) * settings.dt, extra.str());
      }
      progress.finish();
      if (p == 0) {
        run.settledH = run.h.empty() ? 0.0 : run.h.back();
        std::cout << "settled: H = " << std::setprecision(4) << run.settledH << " d (target " << spec.H << ") at t = " << engine->time()
                  << " tau\n";
      }
    }
  } catch (const dem::DemError& e) {
    throw app::InputError(std::string("dem run stopped: ") + e.what());
  }
  if (run.snapshots.empty() || run.snapshots.back().step != engine->steps()) run.snapshots.push_back(app::takeSnapshot(*engine));
  const double wall = record.wallSeconds();
  const long steps = engine->steps() - startSteps;
  const double rate = static_cast<double>(steps) * static_cast<double>(engine->particles().size()) / std::max(wall, 1e-9);
  std::cout << "final: u = " << run.u.back() << " sqrt(gd), h = " << run.h.back() << " d, KE/particle " << run.ke.back()
            << " m g d; " << steps << " steps in " << wall << " s (" << rate << " atom-steps/s), " << engine->neighbors().rebuilds()
            << " list rebuilds\n";

  app::OutputStage stage(dir);
  app::CsvWriter csv({"t", "kinetic_energy", "u", "h", "phase"});
  record.write(csv);
  csv.comment("t in tau; kinetic energy per flowing particle in m g d; u in sqrt(g d); h = 2 sum z / n in d; phase: 0 pluviation, 1 acceleration, 2 flow at theta");
  for (std::size_t k = 0; k < run.t.size(); ++k) csv.row({run.t[k], run.ke[k], run.u[k], run.h[k], run.phaseOf[k]});
  stage.writeText("timeseries.csv", csv.str());
  {
    app::Hdf5Writer h5(stage.stage("dem.h5"));
    record.write(h5, "/");
    h5.attribute("/", "particles", static_cast<double>(n));
    h5.attribute("/", "base_particles", static_cast<double>(chute.baseCount));
    h5.attribute("/", "steps", static_cast<double>(engine->steps()));
    h5.attribute("/", "steps_this_process", static_cast<double>(steps));
    h5.attribute("/", "atom_steps_per_s", rate);
    h5.attribute("/", "settled_H", run.settledH);
    h5.attribute("/", "box", "L = " + std::to_string(chute.box.Lx) + " d, W = " + std::to_string(chute.box.Ly) + " d, periodic in x and y");
    h5.dataset("/time_series/t", run.t);
    h5.dataset("/time_series/kinetic_energy", run.ke);
    h5.dataset("/time_series/u", run.u);
    h5.dataset("/time_series/h", run.h);
    h5.dataset("/time_series/phase", run.phaseOf);
    app::writeSnapshots(h5, run.snapshots, engine->particles(), chute.baseCount, chute.box);
    h5.close();
  }
  stage.writeText("dem.xdmf", app::snapshotsXdmf("dem.h5", run.snapshots.size(), engine->particles().size(), run.snapshots));
  for (const auto& f : stage.commit()) std::cout << "wrote " << f.string() << "\n";
  if (scene.flag("output", "figures") && app::drawFigure("dem_figures.py", {dir}, std::cerr))
    std::cout << "wrote figures in " << dir << "\n";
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
