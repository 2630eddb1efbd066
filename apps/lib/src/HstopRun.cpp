#include "granflow/app/OutputLayout.hpp"
#include "granflow/app/HstopRun.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>

#include "granflow/app/ContractTables.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/DemScene.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/HstopCheckpoint.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/Interrupt.hpp"
#include "granflow/app/RunCost.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"

namespace granflow::app {

const std::vector<std::string>& hstopSections() {
  static const std::vector<std::string> s = {"chute", "contact", "hstop", "output"};
  return s;
}

HstopRunSummary runHstopScene(const Scene& scene, bool resume, const RunIo& io) {
  std::ostream& out = io.out;
  const dem::ProgressHook progressHook = interruptible(io.progress);
  RunRecord record(io.command, scene.resolvedToml());
  const DemCost cost = estimateDemCost(scene, DemProtocol::Hstop);  // refuses a chute too big to build
  const dem::Chute chute = dem::buildChute(chuteSpecFromScene(scene));
  const dem::DemSettings settings = checkedSettings(scene, chute);
  refuseImpossibleCost(scene, DemProtocol::Hstop, cost);  // after the dt check, which names a tiny dt itself
  const dem::HstopSpec spec = hstopSpecFromScene(scene);
  const std::filesystem::path checkpointDir = std::filesystem::path(scene.text("output", "dir")) / "checkpoints";
  const bool outputDirWasAbsent = !std::filesystem::exists(checkpointDir.parent_path());
  const long checkpointEvery = intervalSteps(scene.real("chute", "checkpoint_interval_tau"), settings.dt);
  out << std::setprecision(4) << "hstop: " << chute.flowing() << " " << particleLabel(chute) << ", preset " << demPreset(scene)
      << ", bracket [" << spec.thetaLowDeg << ", " << spec.thetaHighDeg << "] deg to " << spec.resolutionDeg << " deg\n"
      << costLine(cost, demPreset(scene)) << "\n";
  if (!resume) refuseEarlierCheckpoints(checkpointDir);
  if (io.started) io.started(scene.text("output", "dir"));
  dem::SettledBed bed;
  dem::HstopProgress progress;
  std::optional<dem::EngineState> underway;
  HstopRunSummary summary;
  dem::HstopResult& r = summary.result;
  summary.particles = chute.flowing();
  try {
    if (resume) {
      auto ckpt = checkpointToResume<HstopCheckpoint>(checkpointDir, scene.resolvedToml(), io.err, [&](const std::filesystem::path& f) {
        HstopCheckpoint c = readHstopCheckpoint(f);
        checkHstopBisection(c, spec);
        return c;
      });
      bed = std::move(ckpt.bed);
      progress = std::move(ckpt.progress);
      underway = std::move(ckpt.underway);
      record.continueCost(ckpt.threadSeconds);
      out << "resuming from " << ckpt.file.string() << ": " << progress.trials.size() << " trials done"
          << (progress.underway ? ", trial at " + std::to_string(progress.thetaDeg) + " deg under way" : std::string()) << "\n";
    } else {
      bed = dem::pluviate(chute, settings, scene.real("chute", "settle_max_tau"), dem::kRestKePerParticle, progressHook);
      out << "settled: H = " << bed.H << " d (target " << scene.real("chute", "thickness_d") << ") after " << bed.tau << " tau"
          << (bed.atRest ? "" : " (not at rest by settle_max_tau)") << "\n";
      progress.wallSeconds = record.wallSeconds();  // the cost includes the pluviation
      // The first checkpoint holds the settled bed: a resumed run never rains again.
      if (checkpointEvery > 0) writeHstopCheckpoint(checkpointDir, bed, progress, nullptr, record);
    }
    long lastCheckpoint = progress.steps;
    const dem::HstopSampleHook checkpoint = [&](const dem::DemEngine* e, const dem::HstopProgress& p) {
      const long steps = p.steps + (e ? e->steps() : 0);
      // After every trial, and within one every checkpoint_interval_tau.
      std::filesystem::path written;
      if (checkpointEvery > 0 && (!e || checkpointWanted(due(lastCheckpoint, steps, checkpointEvery), checkpointEvery))) {
        written = writeHstopCheckpoint(checkpointDir, bed, p, e, record);
        lastCheckpoint = steps;
      }
      stopIfInterrupted(e ? e->time() : 0.0, written);
    };
    r = dem::runHstop(chute, bed, settings, spec, std::move(progress), underway, progressHook, checkpoint);
  } catch (const dem::DemError& e) {
    throw InputError(std::string("hstop run stopped: ") + e.what());
  }
  summary.costSteps = r.steps + std::llround(bed.tau / settings.dt);
  summary.threadSeconds = record.threadSeconds();
  for (const auto& t : r.trials)
    out << "  theta = " << std::setw(7) << t.thetaDeg << " deg: "
        << (t.flowing ? (t.stillDecelerating ? "flowing (still decelerating at observe_tau)" : "flowing")
                      : (!t.creeping                        ? "stopped"
                         : std::fabs(t.u) < spec.stoppedU ? "stopped (at rest when the creep test decided)"
                                                          : "creeping (not sustained: Fr below creep_froude)"))
        << " (window means u = " << t.uWindow << " sqrt(gd) (Fr = " << t.uWindow / std::sqrt(std::max(t.h, 1e-300)) << "), KE/n = " << t.kePerParticle << " m g d; after " << t.tau << " tau)\n";
  if (!r.bracketed) {
    // The checkpoints hold a bisection that cannot go on (the scene must change): remove them,
    // so a failed run leaves nothing behind.
    for (const auto& f : checkpointsNewestFirst(checkpointDir)) std::filesystem::remove(f);
    std::error_code ec;
    std::filesystem::remove(checkpointDir, ec);  // only if empty
    if (outputDirWasAbsent) std::filesystem::remove(checkpointDir.parent_path(), ec);
    const bool lowFlows = r.trials[0].flowing;
    scene.fail("hstop", lowFlows ? "theta_low_deg" : "theta_high_deg",
               lowFlows ? "the layer flows at the low end of the bracket: lower theta_low_deg"
                        : "the layer stops at the high end of the bracket: raise theta_high_deg");
  }
  out << "theta_stop = " << r.thetaStopDeg << " +- " << r.thetaStopErr << " deg at H = " << r.H << " d (" << r.trials.size()
      << " trials, " << r.steps << " steps, " << r.wallSeconds << " s, " << summary.threadSeconds / 3600.0 << " CPU-h" << (resume ? " with the processes before the resume" : "") << ")\n";

  const flowrule::HstopPoint point{scene.real("chute", "ar"), r.H, r.thetaStopDeg, r.thetaStopErr};
  OutputStage stage(scene.text("output", "dir"));
  stage.writeText("hstop.csv", hstopTableCsv({point}, "granflow hstop, preset " + demPreset(scene), &record));
  CsvWriter trials({"theta_deg", "flowing", "still_decelerating", "creeping", "ke_per_particle", "u_window", "u", "h", "tau"});
  record.write(trials);
  trials.comment("one row per trial: flowing 1/0; still_decelerating 1: classified at observe_tau; creeping 1: not flowing, "
                 "moving with a window Froude number u_window/sqrt(g h) below creep_froude; KE per flowing particle (m g d) and "
                 "u_window (sqrt(g d)) averaged over the last window_tau; u (sqrt(g d)) and h (d) at the decision; tau at theta");
  for (const auto& t : r.trials)
    trials.row({t.thetaDeg, t.flowing ? 1.0 : 0.0, t.stillDecelerating ? 1.0 : 0.0, t.creeping ? 1.0 : 0.0, t.kePerParticle, t.uWindow, t.u,
                t.h, t.tau});
  stage.writeText("hstop_trials.csv", trials.str());
  {
    Hdf5Writer h5(stage.stage("hstop.h5"), hstopLayout());
    record.write(h5, "/");
    h5.attribute("/", "steps", static_cast<double>(r.steps));
    h5.attribute("/", "particles", static_cast<double>(chute.flowing()));
    h5.attribute("/", "settling_tau", bed.tau);
    h5.attribute("/", "wall_time_all_processes_s", r.wallSeconds);
    h5.attribute("/", "thread_time_all_processes_s", summary.threadSeconds);
    writeHstopTable(h5, {point});
    auto column = [&](const char* name, auto get) {
      std::vector<double> v;
      for (const auto& t : r.trials) v.push_back(get(t));
      h5.dataset(std::string("/trials/") + name, v);
    };
    column("theta_deg", [](const dem::HstopTrial& t) { return t.thetaDeg; });
    column("flowing", [](const dem::HstopTrial& t) { return t.flowing ? 1.0 : 0.0; });
    column("still_decelerating", [](const dem::HstopTrial& t) { return t.stillDecelerating ? 1.0 : 0.0; });
    column("creeping", [](const dem::HstopTrial& t) { return t.creeping ? 1.0 : 0.0; });
    column("ke_per_particle", [](const dem::HstopTrial& t) { return t.kePerParticle; });
    column("u_window", [](const dem::HstopTrial& t) { return t.uWindow; });
    column("u", [](const dem::HstopTrial& t) { return t.u; });
    column("h", [](const dem::HstopTrial& t) { return t.h; });
    column("tau", [](const dem::HstopTrial& t) { return t.tau; });
    h5.close();
  }
  for (const auto& f : stage.commit()) out << "wrote " << f.string() << "\n";
  return summary;
}

}  // namespace granflow::app
