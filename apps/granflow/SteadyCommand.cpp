// granflow steady: one steady chute flow (DESIGN section 2). Fill to H, run at theta until u
// and h pass the steady-state test, then average them with block-averaged errors (and, if the
// scene asks, the layer profiles). Writes a row of the steady-flow contract (steady.csv,
// steady.h5) only for a steady run; a run that stops or never settles is reported, its time
// series written, and nothing is averaged.
#include <cmath>
#include <iomanip>
#include <iostream>

#include "Commands.hpp"
#include "granflow/app/ContractTables.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/DemScene.hpp"
#include "granflow/app/Figures.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/Progress.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/SteadyCheckpoint.hpp"

namespace granflow::cli {
namespace {

const char* statusName(dem::SteadyStatus s) {
  return s == dem::SteadyStatus::Steady ? "steady" : s == dem::SteadyStatus::Stopped ? "stopped" : "not_steady";
}

void writeProfiles(app::OutputStage& stage, app::Hdf5Writer& h5, const app::RunRecord& record, const dem::LayerProfile& p) {
  app::CsvWriter csv({"z", "u", "omega_y", "gamma_dot", "phi", "temperature", "sxx", "syy", "szz", "sxz", "szz_kinetic",
                      "sxz_kinetic", "mu", "I", "included"});
  record.write(csv);
  csv.comment("layer centres z (d); u (sqrt(g d)); omega_y, gamma_dot (1/tau); phi volume fraction; temperature (g d); "
              "stress compressive positive (m g / d^2); mu = |sxz|/szz; I = gamma_dot d / sqrt(szz/rho_p); "
              "included: outside exclude_d of the base and the surface");
  for (std::size_t k = 0; k < p.z.size(); ++k)
    csv.row({p.z[k], p.u[k], p.omegaY[k], p.gammaDot[k], p.phi[k], p.temperature[k], p.sxx[k], p.syy[k], p.szz[k], p.sxz[k],
             p.szzKinetic[k], p.sxzKinetic[k], p.mu[k], p.inertialNumber[k], static_cast<double>(p.included[k])});
  stage.writeText("profiles.csv", csv.str());
  const std::pair<const char*, const std::vector<double>*> columns[] = {
      {"z", &p.z}, {"u", &p.u}, {"omega_y", &p.omegaY}, {"gamma_dot", &p.gammaDot}, {"phi", &p.phi},
      {"temperature", &p.temperature}, {"sxx", &p.sxx}, {"syy", &p.syy}, {"szz", &p.szz}, {"sxz", &p.sxz},
      {"mu", &p.mu}, {"I", &p.inertialNumber}};
  for (const auto& [name, v] : columns) h5.dataset(std::string("/profiles/") + name, *v);
  h5.attribute("/profiles", "k_omega", p.kOmega);
  h5.attribute("/profiles", "k_omega_err", p.kOmegaErr);
  h5.attribute("/profiles", "mu_bulk", p.muBulk);
  h5.attribute("/profiles", "samples", static_cast<double>(p.samples));
}

struct SteadyOptions : SceneOptions {
  bool resume = false;
  std::string from;
};

/// A warm start must carry the particles this scene builds: same count, radii and base.
void requireSameChute(const app::CheckpointFile& c, const dem::Chute& chute) {
  const auto& p = c.state.particles;
  const auto& q = chute.particles;
  std::string why;
  if (p.size() != q.size()) why = std::to_string(p.size()) + " particles, this scene has " + std::to_string(q.size());
  else if (c.state.bodies.has_value() != chute.bodies.has_value()) why = c.state.bodies ? "rods, this scene has spheres" : "spheres, this scene has rods";
  else if (p.radius != q.radius) why = "other particle sizes";
  else
    for (std::size_t i = 0; i < chute.baseCount && why.empty(); ++i)
      if (p.x[i] != q.x[i] || p.y[i] != q.y[i] || p.z[i] != q.z[i]) why = "another base";
  if (!why.empty())
    throw app::InputError("--from " + c.file.string() + ": its chute differs from this scene's (" + why +
                          "); a warm start needs the same [chute] ar, length_d, width_d, thickness_d, diameters, "
                          "packing_fraction and seed (theta, [contact] and [steady] may differ)");
  if (c.settledH <= 0.0)
    throw app::InputError("--from " + c.file.string() + ": written during the pluviation, before the bed had settled");
}

int runSteady(const SteadyOptions& o) {
  const app::Scene scene = app::Scene::load(o.scene, {"chute", "contact", "steady", "observables", "output"}, o.overrides);
  const app::RunRecord record(commandLine(), scene.resolvedToml());
  const dem::Chute chute = dem::buildChute(app::chuteSpecFromScene(scene));
  dem::DemSettings settings = app::checkedSettings(scene, chute);
  const dem::SteadySpec spec = app::steadySpecFromScene(scene);
  const std::string dir = scene.text("output", "dir");
  const std::filesystem::path checkpointDir = std::filesystem::path(dir) / "checkpoints";
  const long checkpointEvery = stepsFor(scene.real("chute", "checkpoint_interval_tau"), settings.dt);
  std::cout << std::setprecision(4) << "steady: " << chute.flowing() << " " << app::particleLabel(chute) << ", theta = " << spec.thetaDeg << " deg, preset " << app::demPreset(scene)
            << "; steady when u and h change < " << spec.tolerance * 100 << " % over " << spec.trendWindowTau
            << " tau (at most " << spec.maxTau << " tau), then " << spec.averageTau << " tau averaged\n";
  std::unique_ptr<dem::DemEngine> engine;
  dem::SteadyProgress progress;
  std::string warmStart, resumedFrom;
  try {
    if (o.resume) {
      auto ckpt = app::checkpointToResume<app::SteadyCheckpoint>(checkpointDir, scene.resolvedToml(), std::cerr, app::readSteadyCheckpoint,
                                                                 "; to start anew from its state, use --from");
      progress = std::move(ckpt.progress);
      warmStart = ckpt.warmStart;
      resumedFrom = ckpt.file.string();
      settings.gravity = dem::steadyGravity(spec, progress);
      engine = std::make_unique<dem::DemEngine>(ckpt.state, settings);
      std::cout << "resuming from " << resumedFrom << ": t = " << engine->time() << " tau, step " << engine->steps() << "\n";
    } else if (!o.from.empty()) {
      const std::filesystem::path from(o.from);
      std::optional<app::CheckpointFile> ckpt;
      if (std::filesystem::is_directory(from)) {
        ckpt = app::loadNewest<app::CheckpointFile>(from, std::cerr, app::openCheckpoint);
        if (!ckpt) throw app::InputError("--from " + from.string() + ": no usable checkpoint in this directory");
      } else {
        ckpt = app::openCheckpoint(from);
      }
      requireSameChute(*ckpt, chute);
      warmStart = ckpt->file.string();
      progress = dem::startSteady(spec, ckpt->settledH, ckpt->state.steps);
      settings.gravity = dem::steadyGravity(spec, progress);
      if (ckpt->bedOnly)  // an h_stop checkpoint's settled bed: a new engine on its particles
        engine = dem::startEngine(ckpt->state.particles, ckpt->state.bodies, settings);
      else
        engine = std::make_unique<dem::DemEngine>(ckpt->state, settings);
      std::cout << "warm start from " << warmStart << " (granflow " << ckpt->protocol << ", t = " << ckpt->state.time
                << " tau, settled H = " << ckpt->settledH << " d): "
                << (ckpt->bedOnly ? "its settled bed" : "its particles, velocities and contacts") << "; the steady test starts anew\n";
    } else {
      const dem::SettledBed bed = dem::pluviate(chute, settings, scene.real("chute", "settle_max_tau"), 1e-6, app::phaseProgress(""));
      std::cout << "settled: H = " << bed.H << " d after " << bed.tau << " tau\n";
      progress = dem::startSteady(spec, bed.H, 0);
      progress.wallSeconds = record.wallSeconds();  // the cost includes the pluviation
      settings.gravity = dem::steadyGravity(spec, progress);
      engine = dem::startEngine(bed.particles, bed.bodies, settings);
      // The first checkpoint holds the settled bed: a run stopped later never settles again.
      if (checkpointEvery > 0) app::writeSteadyCheckpoint(checkpointDir, engine->state(), progress, record, warmStart);
    }
  } catch (const dem::DemError& e) {
    throw app::InputError(std::string("steady run stopped: ") + e.what());
  }
  const double settledH = progress.settledH;
  dem::SteadyResult r;
  long lastCheckpoint = engine->steps();
  const dem::SteadySampleHook checkpoint = [&](const dem::DemEngine& e, const dem::SteadyProgress& p) {
    if (due(lastCheckpoint, e.steps(), checkpointEvery)) {
      app::writeSteadyCheckpoint(checkpointDir, e.state(), p, record, warmStart);
      lastCheckpoint = e.steps();
    }
  };
  try {
    r = dem::runSteady(chute, *engine, spec, std::move(progress), app::phaseProgress(""), checkpoint);
  } catch (const dem::DemError& e) {
    throw app::InputError(std::string("steady run stopped: ") + e.what());
  }
  if (r.status == dem::SteadyStatus::Steady)
    std::cout << "steady after " << r.tSteady << " tau; averaged over [" << r.averageStart << ", " << r.averageEnd << "] tau:\n"
              << "  u = " << r.u.mean << " +- " << r.u.stdError << " sqrt(gd)" << (r.u.converged ? "" : " (block error not converged)")
              << ", h = " << r.h.mean << " +- " << r.h.stdError << " d, Fr = " << r.froude << " +- " << r.froudeErr
              << "; drift of u over the window " << r.uChangeInWindow * 100 << " %\n";
  else
    std::cout << (r.status == dem::SteadyStatus::Stopped ? "the flow stopped" : "not steady by max_tau")
              << " (t = " << (r.t.empty() ? 0.0 : r.t.back()) << " tau): nothing averaged, no steady.csv row\n";
  if (r.profile)
    std::cout << "  k_omega = " << r.profile->kOmega << " +- " << r.profile->kOmegaErr << ", bulk mu = " << r.profile->muBulk
              << " (tan theta = " << std::tan(spec.thetaDeg * std::numbers::pi / 180.0) << ")\n";
  if (r.orientation)
    std::cout << "  orientation (" << r.orientation->count << " rod samples): alpha_xz mean " << r.orientation->meanXz << " deg, mode "
              << r.orientation->preferredXz << " deg, S_xz = " << r.orientation->orderXz << "; alpha_xy mean " << r.orientation->meanXy
              << " deg, S_xy = " << r.orientation->orderXy << "\n";
  std::cout << "cost: " << r.steps << " steps, " << r.wallSeconds << " s wall";
  if (!resumedFrom.empty()) std::cout << " (with the processes before the resume; this one " << record.wallSeconds() << " s)";
  std::cout << "\n";

  app::OutputStage stage(dir);
  if (r.status == dem::SteadyStatus::Steady) {
    const flowrule::SteadyPoint point{scene.real("chute", "ar"), spec.thetaDeg, settledH, r.h.mean, r.u.mean, r.h.stdError, r.u.stdError};
    stage.writeText("steady.csv", app::steadyTableCsv({point}, "granflow steady, preset " + app::demPreset(scene)));
  }
  app::CsvWriter ts({"t", "u", "h", "kinetic_energy"});
  record.write(ts);
  ts.comment(std::string("status ") + statusName(r.status) + "; t in tau at theta (negative: acceleration); averaging window [" +
             std::to_string(r.averageStart) + ", " + std::to_string(r.averageEnd) + "]");
  if (!warmStart.empty()) ts.comment("warm start from " + warmStart + " (t = 0 at the warm start)");
  for (std::size_t k = 0; k < r.t.size(); ++k) ts.row({r.t[k], r.useries[k], r.hseries[k], r.ke[k]});
  stage.writeText("steady_timeseries.csv", ts.str());
  app::CsvWriter err({"averaged_tau", "wall_s", "u", "u_err", "h", "h_err"});
  record.write(err);
  err.comment("standard error of the time averages (block averaging) against the averaged simulated time and its wall cost");
  for (const auto& e : r.errorVsTime) err.row({e.averagedTau, e.wallSeconds, e.u, e.uErr, e.h, e.hErr});
  stage.writeText("error_vs_time.csv", err.str());
  {
    app::Hdf5Writer h5(stage.stage("steady.h5"));
    record.write(h5, "/");
    h5.attribute("/", "status", std::string(statusName(r.status)));
    h5.attribute("/", "steps", static_cast<double>(r.steps));
    h5.attribute("/", "particles", static_cast<double>(chute.flowing()));
    h5.attribute("/", "H", settledH);
    h5.attribute("/", "t_steady_tau", r.tSteady);
    h5.attribute("/", "wall_time_all_processes_s", r.wallSeconds);
    h5.attribute("/", "warm_start_from", warmStart);
    h5.attribute("/", "resumed_from", resumedFrom);
    h5.attribute("/", "average_start_tau", r.averageStart);
    h5.attribute("/", "average_end_tau", r.averageEnd);
    if (r.status == dem::SteadyStatus::Steady) {
      app::writeSteadyTable(h5, {flowrule::SteadyPoint{scene.real("chute", "ar"), spec.thetaDeg, settledH, r.h.mean, r.u.mean, r.h.stdError, r.u.stdError}});
      h5.attribute("/steady", "froude", r.froude);
      h5.attribute("/steady", "froude_err", r.froudeErr);
      h5.attribute("/steady", "u_block_converged", r.u.converged ? 1.0 : 0.0);
    }
    h5.dataset("/time_series/t", r.t);
    h5.dataset("/time_series/u", r.useries);
    h5.dataset("/time_series/h", r.hseries);
    h5.dataset("/time_series/kinetic_energy", r.ke);
    if (r.profile) writeProfiles(stage, h5, record, *r.profile);
    if (r.orientation) {
      const auto& ori = *r.orientation;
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
    h5.close();
  }
  for (const auto& f : stage.commit()) std::cout << "wrote " << f.string() << "\n";
  if (scene.flag("output", "figures") && app::drawFigure("steady_figures.py", {dir}, std::cerr))
    std::cout << "wrote figures in " << dir << "\n";
  return 0;
}

}  // namespace

void addSteadyCommand(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("steady", "one steady chute flow from DEM: steady-state detection, time averages of u and h with "
                                           "block-averaged errors, optional profiles (sections [chute] [contact] [steady] "
                                           "[observables] [output])");
  auto o = std::make_shared<SteadyOptions>();
  o->add(*cmd);
  auto* resume = cmd->add_flag("--resume", o->resume, "continue from the newest valid checkpoint in <output.dir>/checkpoints (same scene)");
  cmd->add_option("--from", o->from,
                  "warm start: begin at theta from the particles, velocities and contacts of a granflow dem or steady checkpoint "
                  "(a file, or a checkpoints directory for its newest) of the same chute, instead of a fresh pluviation")
      ->excludes(resume);
  cmd->callback([&run, o] { run = [o] { return runSteady(*o); }; });
}

}  // namespace granflow::cli
