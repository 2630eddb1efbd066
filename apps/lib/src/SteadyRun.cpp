#include "granflow/app/OutputLayout.hpp"
#include "granflow/app/SteadyRun.hpp"
#include "granflow/app/RunCost.hpp"

#include "granflow/app/Interrupt.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>

#include "granflow/app/ContractTables.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/DemScene.hpp"
#include "granflow/app/Figures.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/SteadyCheckpoint.hpp"

namespace granflow::app {
namespace {

void writeProfiles(OutputStage& stage, Hdf5Writer& h5, const RunRecord& record, const dem::LayerProfile& p) {
  CsvWriter csv({"z", "u", "omega_y", "gamma_dot", "phi", "temperature", "sxx", "syy", "szz", "sxz", "szz_kinetic",
                 "sxz_kinetic", "mu", "I", "included", "u_err", "phi_err", "omega_y_err", "mu_err"});
  record.write(csv);
  csv.comment("layer centres z (d); u (sqrt(g d)); omega_y, gamma_dot (1/tau); phi volume fraction; temperature (g d); "
              "stress compressive positive (m g / d^2); mu = |sxz|/szz; I = gamma_dot d / sqrt(szz/rho_p); "
              "included: outside exclude_d of the base and the surface; *_err: standard errors of the layer means "
              "(block averages of the snapshots; nan when unknown)");
  for (std::size_t k = 0; k < p.z.size(); ++k)
    csv.row({p.z[k], p.u[k], p.omegaY[k], p.gammaDot[k], p.phi[k], p.temperature[k], p.sxx[k], p.syy[k], p.szz[k], p.sxz[k],
             p.szzKinetic[k], p.sxzKinetic[k], p.mu[k], p.inertialNumber[k], static_cast<double>(p.included[k]), p.uErr[k],
             p.phiErr[k], p.omegaYErr[k], p.muErr[k]});
  stage.writeText("profiles.csv", csv.str());
  const std::pair<const char*, const std::vector<double>*> columns[] = {
      {"z", &p.z}, {"u", &p.u}, {"omega_y", &p.omegaY}, {"gamma_dot", &p.gammaDot}, {"phi", &p.phi},
      {"temperature", &p.temperature}, {"sxx", &p.sxx}, {"syy", &p.syy}, {"szz", &p.szz}, {"sxz", &p.sxz},
      {"mu", &p.mu}, {"I", &p.inertialNumber}, {"u_err", &p.uErr}, {"phi_err", &p.phiErr},
      {"omega_y_err", &p.omegaYErr}, {"mu_err", &p.muErr}};
  for (const auto& [name, v] : columns) h5.dataset(std::string("/profiles/") + name, *v);
  h5.attribute("/profiles", "k_omega", p.kOmega);
  h5.attribute("/profiles", "k_omega_err", p.kOmegaErr);
  h5.attribute("/profiles", "mu_bulk", p.muBulk);
  h5.attribute("/profiles", "samples", static_cast<double>(p.samples));
}

void writeOrientation(Hdf5Writer& h5, const dem::OrientationSummary& ori) {
  std::vector<double> centres;
  for (std::size_t k = 0; k < ori.pdfXz.size(); ++k)
    centres.push_back(-90.0 + (static_cast<double>(k) + 0.5) * 180.0 / static_cast<double>(ori.pdfXz.size()));
  h5.dataset("/orientation/angle_deg", centres);
  h5.dataset("/orientation/pdf_alpha_xz", ori.pdfXz);
  h5.dataset("/orientation/pdf_alpha_xy", ori.pdfXy);
  h5.attribute("/orientation", "mean_alpha_xz_deg", ori.meanXz);
  h5.attribute("/orientation", "mean_alpha_xy_deg", ori.meanXy);
  h5.attribute("/orientation", "S_xz", ori.orderXz);
  h5.attribute("/orientation", "S_xy", ori.orderXy);
  h5.attribute("/orientation", "preferred_alpha_xz_deg", ori.preferredXz);
  h5.attribute("/orientation", "samples", static_cast<double>(ori.count));
}

void report(std::ostream& out, const dem::SteadyResult& r, const dem::SteadySpec& spec) {
  if (r.status == dem::SteadyStatus::Steady)
    out << "steady after " << r.tSteady << " tau; averaged over [" << r.averageStart << ", " << r.averageEnd << "] tau:\n"
        << "  u = " << r.u.mean << " +- " << r.u.stdError << " sqrt(gd)" << (r.u.converged ? "" : " (block error not converged)")
        << ", h = " << r.h.mean << " +- " << r.h.stdError << " d, Fr = " << r.froude << " +- " << r.froudeErr
        << "; drift of u over the window " << r.uChangeInWindow * 100 << " %\n";
  else
    out << (r.status == dem::SteadyStatus::Stopped ? "the flow stopped" : "not steady by max_tau")
        << " (t = " << (r.t.empty() ? 0.0 : r.t.back()) << " tau): nothing averaged, no steady.csv row\n";
  if (r.profile) {
    out << "  k_omega = " << r.profile->kOmega << " +- " << r.profile->kOmegaErr << ", bulk mu = " << r.profile->muBulk
        << " (tan theta = " << std::tan(spec.thetaDeg * std::numbers::pi / 180.0) << ")\n";
    // Say why a summary is nan: the summaries use only layers outside the excluded zones.
    const auto used = std::count(r.profile->included.begin(), r.profile->included.end(), 1);
    const auto& obs = spec.observation;
    if (used < 2)
      out << "  (" << (used == 0 ? "k_omega and bulk mu are nan: no layer" : "the error of k_omega is nan: only one layer")
          << " of layer_d = " << obs.layerD << " d lies outside the excluded zones (exclude_d = " << obs.excludeD
          << " d at the base and below the surface) of this " << r.h.mean << " d flow; lower [observables] exclude_d or layer_d)\n";
  }
  if (r.orientation)
    out << "  orientation (" << r.orientation->count << " rod samples): alpha_xz mean " << r.orientation->meanXz << " deg, mode "
        << r.orientation->preferredXz << " deg, S_xz = " << r.orientation->orderXz << "; alpha_xy mean " << r.orientation->meanXy
        << " deg, S_xy = " << r.orientation->orderXy << "\n";
}

}  // namespace

const std::vector<std::string>& steadySections() {
  static const std::vector<std::string> s = {"chute", "contact", "steady", "observables", "output"};
  return s;
}

const char* steadyStatusName(dem::SteadyStatus s) {
  return s == dem::SteadyStatus::Steady ? "steady" : s == dem::SteadyStatus::Stopped ? "stopped" : "not_steady";
}

void requireSameChute(const CheckpointFile& c, const dem::Chute& chute) {
  const auto& p = c.state.particles;
  const auto& q = chute.particles;
  std::string why;
  if (p.size() != q.size()) why = std::to_string(p.size()) + " particles, this scene has " + std::to_string(q.size());
  else if (c.state.bodies.has_value() != chute.bodies.has_value()) why = c.state.bodies ? "rods, this scene has spheres" : "spheres, this scene has rods";
  else
    for (std::size_t k = 0; k < p.size() && why.empty(); ++k)  // sphere k of the state is the scene's origin[k] (the renumbering)
      if (p.radius[k] != q.radius[c.state.origin.empty() ? k : c.state.origin[k]]) why = "other particle sizes";
  if (why.empty())
    for (std::size_t i = 0; i < chute.baseCount && why.empty(); ++i)
      if (p.x[i] != q.x[i] || p.y[i] != q.y[i] || p.z[i] != q.z[i]) why = "another base";
  if (!why.empty())
    throw InputError("--from " + c.file.string() + ": its chute differs from this scene's (" + why +
                     "); a warm start needs the same [chute] ar, length_d, width_d, thickness_d, diameters, "
                     "packing_fraction and seed (theta, [contact] and [steady] may differ)");
  if (c.settledH <= 0.0)
    throw InputError("--from " + c.file.string() + ": written during the pluviation, before the bed had settled");
}

SteadyRunSummary runSteadyScene(const Scene& scene, const SteadyRunOptions& o, const RunIo& io) {
  const dem::ProgressHook progressHook = interruptible(io.progress);
  std::ostream& out = io.out;
  RunRecord record(io.command, scene.resolvedToml());
  const DemCost cost = estimateDemCost(scene, DemProtocol::Steady, !o.from.empty());  // refuses a chute too big to build
  const dem::Chute chute = dem::buildChute(chuteSpecFromScene(scene));
  dem::DemSettings settings = checkedSettings(scene, chute);
  refuseImpossibleCost(scene, DemProtocol::Steady, cost);  // after the dt check, which names a tiny dt itself
  const dem::SteadySpec spec = steadySpecFromScene(scene);
  const std::string dir = scene.text("output", "dir");
  const std::filesystem::path checkpointDir = std::filesystem::path(dir) / "checkpoints";
  const long checkpointEvery = intervalSteps(scene.real("chute", "checkpoint_interval_tau"), settings.dt);
  out << std::setprecision(4) << "steady: " << chute.flowing() << " " << particleLabel(chute) << ", theta = " << spec.thetaDeg
      << " deg, preset " << demPreset(scene) << "; steady when u and h change < " << spec.tolerance * 100 << " % over "
      << spec.trendWindowTau << " tau (at most " << spec.maxTau << " tau), then " << spec.averageTau << " tau averaged\n"
      << costLine(cost, demPreset(scene)) << "\n";
  if (!o.resume) refuseEarlierCheckpoints(checkpointDir);
  std::unique_ptr<dem::DemEngine> engine;
  dem::SteadyProgress progress;
  SteadyRunSummary summary;
  std::string resumedFrom;
  try {
    if (o.resume) {
      const std::string now = scene.resolvedToml();
      std::function<bool(const std::string&)> same;
      if (o.extend) same = [&now](const std::string& saved) { return saved == now || differsOnlyByLongerMaxTau(saved, now); };
      auto ckpt = checkpointToResume<SteadyCheckpoint>(checkpointDir, now, io.err, readSteadyCheckpoint,
                                                       "; to start anew from its state, use --from", same);
      progress = std::move(ckpt.progress);
      summary.warmStart = ckpt.warmStart;
      resumedFrom = ckpt.file.string();
      record.continueCost(ckpt.threadSeconds);
      settings.gravity = dem::steadyGravity(spec, progress);
      engine = std::make_unique<dem::DemEngine>(ckpt.state, settings);
      out << "resuming from " << resumedFrom << ": t = " << engine->time() << " tau, step " << engine->steps() << "\n";
    } else if (!o.from.empty()) {
      std::optional<CheckpointFile> ckpt;
      try {
        ckpt = openCheckpointOrNewest(o.from, io.err);
      } catch (const InputError& e) {
        throw InputError("--from " + std::string(e.what()));
      }
      requireSameChute(*ckpt, chute);
      summary.warmStart = ckpt->file.string();
      progress = dem::startSteady(spec, ckpt->settledH, ckpt->state.steps);
      settings.gravity = dem::steadyGravity(spec, progress);
      if (ckpt->bedOnly)  // an h_stop checkpoint's settled bed: a new engine on its particles
        engine = dem::startEngine(ckpt->state.particles, ckpt->state.bodies, settings);
      else
        engine = std::make_unique<dem::DemEngine>(ckpt->state, settings);
      out << "warm start from " << summary.warmStart << " (granflow " << ckpt->protocol << ", t = " << ckpt->state.time
          << " tau, settled H = " << ckpt->settledH << " d): "
          << (ckpt->bedOnly ? "its settled bed" : "its particles, velocities and contacts") << "; the steady test starts anew\n";
    } else {
      const dem::SettledBed bed = dem::pluviate(chute, settings, scene.real("chute", "settle_max_tau"), dem::kRestKePerParticle, progressHook);
      out << "settled: H = " << bed.H << " d after " << bed.tau << " tau\n";
      progress = dem::startSteady(spec, bed.H, 0);
      progress.wallSeconds = record.wallSeconds();  // the cost includes the pluviation
      progress.settleSteps = std::llround(bed.tau / settings.dt);
      settings.gravity = dem::steadyGravity(spec, progress);
      engine = dem::startEngine(bed.particles, bed.bodies, settings);
      // The first checkpoint holds the settled bed: a run stopped later never settles again.
      if (checkpointEvery > 0) writeSteadyCheckpoint(checkpointDir, engine->state(), progress, record, summary.warmStart);
    }
  } catch (const dem::DemError& e) {
    throw InputError(std::string("steady run stopped: ") + e.what());
  }
  if (io.started) io.started(dir);
  summary.settledH = progress.settledH;
  summary.particles = chute.flowing();
  long lastCheckpoint = engine->steps();
  const dem::SteadySampleHook checkpoint = [&](const dem::DemEngine& e, const dem::SteadyProgress& p) {
    std::filesystem::path written;
    if (checkpointWanted(due(lastCheckpoint, e.steps(), checkpointEvery), checkpointEvery)) {
      written = writeSteadyCheckpoint(checkpointDir, e.state(), p, record, summary.warmStart);
      lastCheckpoint = e.steps();
    }
    stopIfInterrupted(e.time(), written);
  };
  try {
    summary.result = dem::continueSteady(chute, *engine, spec, progress, progressHook, checkpoint);
  } catch (const dem::DemError& e) {
    throw InputError(std::string("steady run stopped: ") + e.what());
  }
  const dem::SteadyResult& r = summary.result;
  summary.costSteps = r.steps + progress.settleSteps;
  summary.threadSeconds = record.threadSeconds();
  report(out, r, spec);
  out << "cost: " << r.steps << " steps, " << r.wallSeconds << " s wall, " << summary.threadSeconds / 3600.0 << " CPU-h";
  if (!resumedFrom.empty()) out << " (with the processes before the resume; this one " << record.wallSeconds() << " s)";
  out << "\n";

  OutputStage stage(dir);
  const double settledH = summary.settledH;
  const flowrule::SteadyPoint point{scene.real("chute", "ar"), spec.thetaDeg, settledH, r.h.mean, r.u.mean, r.h.stdError, r.u.stdError};
  if (r.status == dem::SteadyStatus::Steady)
    stage.writeText("steady.csv", steadyTableCsv({point}, "granflow steady, preset " + demPreset(scene), &record));
  CsvWriter ts({"t", "u", "h", "kinetic_energy"});
  record.write(ts);
  ts.comment(std::string("status ") + steadyStatusName(r.status) + "; t in tau at theta (negative: acceleration); averaging window [" +
             std::to_string(r.averageStart) + ", " + std::to_string(r.averageEnd) + "]");
  if (!summary.warmStart.empty()) ts.comment("warm start from " + summary.warmStart + " (t = 0 at the warm start)");
  for (std::size_t k = 0; k < r.t.size(); ++k) ts.row({r.t[k], r.useries[k], r.hseries[k], r.ke[k]});
  stage.writeText("steady_timeseries.csv", ts.str());
  CsvWriter err({"averaged_tau", "wall_s", "u", "u_err", "h", "h_err"});
  record.write(err);
  err.comment("standard error of the time averages (block averaging) against the averaged simulated time and its wall cost");
  for (const auto& e : r.errorVsTime) err.row({e.averagedTau, e.wallSeconds, e.u, e.uErr, e.h, e.hErr});
  stage.writeText("error_vs_time.csv", err.str());
  {
    Hdf5Writer h5(stage.stage("steady.h5"), steadyLayout());
    record.write(h5, "/");
    h5.attribute("/", "status", std::string(steadyStatusName(r.status)));
    h5.attribute("/", "steps", static_cast<double>(r.steps));
    h5.attribute("/", "pluviation_steps", static_cast<double>(progress.settleSteps));
    h5.attribute("/", "particles", static_cast<double>(chute.flowing()));
    h5.attribute("/", "H_d", settledH);
    h5.attribute("/", "t_steady_tau", r.tSteady);
    h5.attribute("/", "wall_time_all_processes_s", r.wallSeconds);
    h5.attribute("/", "thread_time_all_processes_s", summary.threadSeconds);
    h5.attribute("/", "warm_start_from", summary.warmStart);
    h5.attribute("/", "resumed_from", resumedFrom);
    h5.attribute("/", "average_start_tau", r.averageStart);
    h5.attribute("/", "average_end_tau", r.averageEnd);
    if (r.status == dem::SteadyStatus::Steady) {
      writeSteadyTable(h5, {point});
      h5.attribute("/steady", "froude", r.froude);
      h5.attribute("/steady", "froude_err", r.froudeErr);
      h5.attribute("/steady", "u_block_converged", r.u.converged ? 1.0 : 0.0);
    }
    h5.dataset("/time_series/t", r.t);
    h5.dataset("/time_series/u", r.useries);
    h5.dataset("/time_series/h", r.hseries);
    h5.dataset("/time_series/kinetic_energy", r.ke);
    if (r.profile) writeProfiles(stage, h5, record, *r.profile);
    if (r.orientation) writeOrientation(h5, *r.orientation);
    h5.close();
  }
  // Before the commit: a run whose outputs exist is finished, and its final state is then there too.
  if (!o.finalStateDir.empty()) writeSteadyCheckpoint(o.finalStateDir, engine->state(), progress, record, summary.warmStart, 1);
  for (const auto& f : stage.commit()) out << "wrote " << f.string() << "\n";
  // A run that is not steady has no steady-flow row: an earlier run's must not stay beside its outputs.
  if (r.status != dem::SteadyStatus::Steady && std::filesystem::remove(stage.finalPath("steady.csv")))
    out << "removed the earlier run's " << stage.finalPath("steady.csv").string() << "\n";
  if (scene.flag("output", "figures") && drawFigure("steady_figures.py", {dir}, io.err)) out << "wrote figures in " << dir << "\n";
  return summary;
}

}  // namespace granflow::app
