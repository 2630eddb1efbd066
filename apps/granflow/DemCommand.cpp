// granflow dem: fill the periodic rough chute by pluviation, (optionally) accelerate at 60 deg,
// tilt to theta and run; a time series of kinetic energy, mean velocity and thickness.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "Commands.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/DemScene.hpp"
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

struct Series {
  std::vector<double> t, ke, u, h, phase;
};

int runDem(const SceneOptions& o) {
  const app::Scene scene = app::Scene::load(o.scene, {"chute", "contact", "output"}, o.overrides);
  const app::RunRecord record(commandLine(), scene.resolvedToml());
  const dem::ChuteSpec spec = app::chuteSpecFromScene(scene);
  const dem::Chute chute = dem::buildChute(spec);
  dem::DemSettings settings = app::checkedSettings(scene, chute);
  settings.gravity = dem::tiltedGravity(0.0);
  auto engine = std::make_unique<dem::DemEngine>(chute.particles, settings);
  if (engine->coarseStep())
    std::cerr << "warning: dt = " << settings.dt << " tau is above t_c/35 = " << engine->lightestContactTime() / 35.0
              << " tau of the lightest pair\n";
  const std::size_t n = chute.flowing();
  std::cout << "dem: " << n << " spheres on a " << chute.nx << " x " << chute.ny << " base, L = " << spec.L
            << " d, W = " << spec.W << " d, k_n = " << settings.contact.kn << " m g/d, dt = " << settings.dt << " tau\n";

  Series series;
  const double interval = scene.real("chute", "sample_interval_tau");
  const long every = std::max(1L, static_cast<long>(std::llround(interval / settings.dt)));
  auto sample = [&](double phase) {
    series.t.push_back(engine->time());
    series.ke.push_back(engine->kineticEnergy() / static_cast<double>(n));
    series.u.push_back(dem::meanVelocity(chute, engine->particles()));
    series.h.push_back(dem::layerThickness(chute, engine->particles()));
    series.phase.push_back(phase);
  };
  const auto start = std::chrono::steady_clock::now();
  auto runPhase = [&](double duration, double phase, const char* label, bool stopWhenSettled) {
    const long steps = static_cast<long>(std::llround(duration / settings.dt));
    app::Progress progress(label, duration, "tau");
    int quiet = 0;
    for (long k = 0; k < steps; k += every) {
      engine->run(std::min(every, steps - k));
      sample(phase);
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::ostringstream extra;
      extra << static_cast<long>(static_cast<double>(engine->steps()) / std::max(elapsed, 1e-9)) << " steps/s";
      progress.update(static_cast<double>(k + every) * settings.dt, extra.str());
      if (stopWhenSettled) {
        quiet = series.ke.back() < 1e-6 ? quiet + 1 : 0;
        if (quiet >= 3) break;
      }
    }
    progress.finish();
  };
  try {
    runPhase(scene.real("chute", "settle_max_tau"), 0.0, "pluviation", true);
    const double H = series.h.back();
    std::cout << "settled: H = " << std::setprecision(4) << H << " d (target " << spec.H << ") at t = " << engine->time()
              << " tau\n";
    if (scene.flag("chute", "accelerate")) {
      engine->setGravity(dem::tiltedGravity(scene.real("chute", "accelerate_angle_deg")));
      runPhase(scene.real("chute", "accelerate_time_tau"), 1.0, "acceleration", false);
    }
    engine->setGravity(dem::tiltedGravity(scene.real("chute", "theta_deg")));
    runPhase(scene.real("chute", "t_end_tau"), 2.0, "flow", false);
  } catch (const dem::DemError& e) {
    throw app::InputError(std::string("dem run stopped: ") + e.what());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double rate = static_cast<double>(engine->steps()) * static_cast<double>(engine->particles().size()) / wall;
  std::cout << "final: u = " << series.u.back() << " sqrt(gd), h = " << series.h.back() << " d, KE/particle "
            << series.ke.back() << " m g d; " << engine->steps() << " steps in " << wall << " s (" << rate
            << " atom-steps/s), " << engine->neighbors().rebuilds() << " list rebuilds\n";

  const std::string dir = scene.text("output", "dir");
  app::OutputStage stage(dir);
  app::CsvWriter csv({"t", "kinetic_energy", "u", "h", "phase"});
  record.write(csv);
  csv.comment("t in tau; kinetic energy per flowing particle in m g d; u in sqrt(g d); h = 2 sum z / n in d; phase: 0 pluviation, 1 acceleration, 2 flow at theta");
  for (std::size_t k = 0; k < series.t.size(); ++k) csv.row({series.t[k], series.ke[k], series.u[k], series.h[k], series.phase[k]});
  stage.writeText("timeseries.csv", csv.str());
  {
    app::Hdf5Writer h5(stage.stage("dem.h5"));
    record.write(h5, "/");
    h5.attribute("/", "particles", static_cast<double>(n));
    h5.attribute("/", "steps", static_cast<double>(engine->steps()));
    h5.attribute("/", "atom_steps_per_s", rate);
    h5.dataset("/time_series/t", series.t);
    h5.dataset("/time_series/kinetic_energy", series.ke);
    h5.dataset("/time_series/u", series.u);
    h5.dataset("/time_series/h", series.h);
    h5.dataset("/time_series/phase", series.phase);
    const auto& p = engine->particles();
    std::vector<double> pos;
    for (std::size_t i = 0; i < p.size(); ++i) { pos.push_back(p.x[i]); pos.push_back(p.y[i]); pos.push_back(p.z[i]); }
    h5.dataset("/particles/position", pos, {p.size(), 3});
    h5.dataset("/particles/radius", p.radius);
    h5.close();
  }
  for (const auto& f : stage.commit()) std::cout << "wrote " << f.string() << "\n";
  return 0;
}

}  // namespace

void addDemCommand(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("dem", "DEM of spheres on the periodic rough incline: pluviation, acceleration, "
                                        "flow at theta (sections [chute] [contact] [output])");
  auto o = std::make_shared<SceneOptions>();
  o->add(*cmd);
  cmd->callback([&run, o] { run = [o] { return runDem(*o); }; });
}

}  // namespace granflow::cli
