#include "granflow/app/OutputLayout.hpp"
#include "granflow/app/DemRun.hpp"

#include "granflow/app/Interrupt.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "granflow/app/CsvTable.hpp"
#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/DemScene.hpp"
#include "granflow/app/RunCost.hpp"
#include "granflow/app/DemSnapshots.hpp"
#include "granflow/app/Figures.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/dem/Chute.hpp"
#include "granflow/dem/ChuteRun.hpp"
#include "granflow/dem/DemEngine.hpp"

namespace granflow::app {
namespace {


}  // namespace

const std::vector<std::string>& demSections() {
  static const std::vector<std::string> s = {"chute", "contact", "output"};
  return s;
}

void runDemScene(const Scene& scene, bool resume, const RunIo& io) {
  std::ostream& out = io.out;
  const RunRecord record(io.command, scene.resolvedToml());
  const dem::ChuteSpec cspec = chuteSpecFromScene(scene);
  const DemCost cost = estimateDemCost(scene, DemProtocol::Run);  // refuses a chute too big to build
  const dem::Chute chute = dem::buildChute(cspec);
  dem::DemSettings settings = checkedSettings(scene, chute);
  refuseImpossibleCost(scene, DemProtocol::Run, cost);  // after the dt check, which names a tiny dt itself
  const std::string dir = scene.text("output", "dir");
  const std::filesystem::path checkpointDir = std::filesystem::path(dir) / "checkpoints";
  const dem::ChuteRunSpec spec = chuteRunSpecFromScene(scene);

  if (!resume) refuseEarlierCheckpoints(checkpointDir);
  DemRunProgress run;
  std::unique_ptr<dem::DemEngine> engine;
  if (resume) {
    auto ckpt = checkpointToResume<DemCheckpoint>(checkpointDir, scene.resolvedToml(), io.err, readDemCheckpoint);
    run = std::move(ckpt.progress);
    settings.gravity = dem::chuteGravity(spec, run.chute.phase);
    engine = std::make_unique<dem::DemEngine>(ckpt.state, settings);
    out << "resuming from " << ckpt.file.string() << ": " << dem::chutePhaseName(run.chute.phase) << ", t = " << engine->time() << " tau, step "
        << engine->steps() << "\n";
  } else {
    settings.gravity = dem::chuteGravity(spec, dem::ChutePhase::Pluviation);
    engine = dem::startEngine(chute.particles, chute.bodies, settings);
  }
  if (io.started) io.started(dir);
  if (engine->coarseStep())
    io.err << "warning: dt = " << settings.dt << " tau is above t_c/35 = " << engine->lightestContactTime() / 35.0
           << " tau of the lightest pair\n";
  const std::size_t n = chute.flowing();
  out << "dem: " << n << (chute.bodies ? " rods" : " spheres") << " on a " << chute.nx << " x " << chute.ny << " base, L = " << chute.box.Lx
      << " d, W = " << chute.box.Ly << " d"
      << (chute.bodies ? " (" + std::to_string(cspec.L).substr(0, 5) + " x " + std::to_string(cspec.W).substr(0, 5) + " rod lengths)" : std::string())
      << ", k_n = " << settings.contact.kn << " m g/d, dt = " << settings.dt << " tau\n"
      << costLine(cost, demPreset(scene)) << "\n";

  const long snapshotEvery = intervalSteps(scene.real("chute", "snapshot_interval_tau"), settings.dt);
  const long checkpointEvery = intervalSteps(scene.real("chute", "checkpoint_interval_tau"), settings.dt);
  const auto start = std::chrono::steady_clock::now();
  const long startSteps = engine->steps();
  long lastSample = startSteps;
  bool settledReported = run.chute.phase != dem::ChutePhase::Pluviation;
  const dem::ChuteSampleHook onSample = [&](const dem::DemEngine& e, const dem::ChuteRunProgress& p) {
    if (!settledReported && p.phase != dem::ChutePhase::Pluviation) {
      settledReported = true;
      out << "settled: H = " << std::setprecision(4) << p.settledH << " d (target " << cspec.H << ")"
          << (p.quiet >= dem::kRestChecks ? "" : " (not at rest by settle_max_tau)") << "\n";
    }
    if (due(lastSample, e.steps(), snapshotEvery)) run.snapshots.push_back(takeSnapshot(e));
    std::filesystem::path written;
    if (checkpointWanted(due(lastSample, e.steps(), checkpointEvery), checkpointEvery)) {
      run.chute = p;  // the series so far
      written = writeDemCheckpoint(checkpointDir, e.state(), run, record);
    }
    stopIfInterrupted(e.time(), written);
    lastSample = e.steps();
  };
  try {
    dem::ChuteRunProgress progress = run.chute;
    dem::runChute(chute, *engine, spec, progress, interruptible(io.progress), onSample);
    run.chute = std::move(progress);
  } catch (const dem::DemError& e) {
    throw InputError(std::string("dem run stopped: ") + e.what());
  }
  const auto& series = run.chute;
  if (run.snapshots.empty() || run.snapshots.back().step != engine->steps()) run.snapshots.push_back(takeSnapshot(*engine));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const long steps = engine->steps() - startSteps;
  const double rate = static_cast<double>(steps) * static_cast<double>(engine->particles().size()) / std::max(wall, 1e-9);
  out << "final: u = " << series.u.back() << " sqrt(gd), h = " << series.h.back() << " d, KE/particle " << series.ke.back() << " m g d; "
      << steps << " steps in " << wall << " s (" << rate << " atom-steps/s), " << engine->neighbors().rebuilds() << " list rebuilds\n";

  OutputStage stage(dir);
  CsvWriter csv({"t", "kinetic_energy", "u", "h", "phase"});
  record.write(csv);
  csv.comment("t in tau; kinetic energy per flowing particle in m g d; u in sqrt(g d); h = 2 sum z / n in d; phase: 0 pluviation "
              "(sampled every 0.5 tau, the rest test's cadence), 1 acceleration, 2 flow at theta");
  for (std::size_t k = 0; k < series.t.size(); ++k) csv.row({series.t[k], series.ke[k], series.u[k], series.h[k], series.phaseOf[k]});
  stage.writeText("timeseries.csv", csv.str());
  {
    Hdf5Writer h5(stage.stage("dem.h5"), demLayout());
    record.write(h5, "/");
    h5.attribute("/", "particles", static_cast<double>(n));
    h5.attribute("/", "base_particles", static_cast<double>(chute.baseCount));
    h5.attribute("/", "steps", static_cast<double>(engine->steps()));
    h5.attribute("/", "steps_this_process", static_cast<double>(steps));
    h5.attribute("/", "atom_steps_per_s", rate);
    h5.attribute("/", "settled_H_d", series.settledH);
    h5.attribute("/", "box", "L = " + std::to_string(chute.box.Lx) + " d, W = " + std::to_string(chute.box.Ly) + " d, periodic in x and y");
    h5.dataset("/time_series/t", series.t);
    h5.dataset("/time_series/kinetic_energy", series.ke);
    h5.dataset("/time_series/u", series.u);
    h5.dataset("/time_series/h", series.h);
    h5.dataset("/time_series/phase", series.phaseOf);
    writeSnapshots(h5, run.snapshots, engine->particlesInOriginalOrder(), chute.baseCount, chute.box);
    h5.close();
  }
  stage.writeText("dem.xdmf", snapshotsXdmf("dem.h5", run.snapshots.size(), engine->particles().size(), run.snapshots));
  for (const auto& f : stage.commit()) out << "wrote " << f.string() << "\n";
  if (scene.flag("output", "figures") && drawFigure("dem_figures.py", {dir}, io.err)) out << "wrote figures in " << dir << "\n";
}

}  // namespace granflow::app
