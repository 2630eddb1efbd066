// granflow compare: what particle shape does to a runout. One release scenario for a list of
// aspect ratios, each with Monte Carlo error bars.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "Commands.hpp"
#include "granflow/app/CommandLog.hpp"
#include "granflow/app/CompareStudy.hpp"
#include "granflow/app/CompareStudy2D.hpp"
#include "granflow/app/RunCost.hpp"
#include "granflow/app/Figures.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/Scene.hpp"

namespace granflow::cli {
namespace {

std::string pm(double v, double e, int prec) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(prec) << v << " ± " << e;
  return s.str();
}

int runCompare2DCommand(const app::Scene& scene, const app::RunRecord& record) {
  const app::Runout2DScenario base = app::buildRunout2DScenario(scene);
  const app::CompareOptions options = app::CompareOptions::fromScene(scene);
  app::CommandLog log(std::cout, std::cerr);
  std::ostream& out = log.out();
  log.open(scene.text("output", "dir"), commandLine(), scene.resolvedToml());
  const auto& g = base.grid;
  out << "compare (2-D): law " << flowrule::frictionLawNames()[static_cast<std::size_t>(base.physics.frictionSpec.kind)]
      << ", calibration " << base.physics.calibration.calibration->source() << "\n"
      << "         " << base.surface->describe() << "\n         " << g.nx << " x " << g.ny << " cells of " << g.dx
      << " m; release " << std::setprecision(4) << base.releaseVolume << " m^3; " << options.samples
      << " Monte Carlo samples per AR; threshold " << base.run.coveredDepth << " m\n";
  const app::CompareResult2D res = app::runCompare2D(scene, base, options, true);
  out << "\n" << std::left << std::setw(6) << "AR" << std::setw(22) << "reach (m)" << std::setw(20) << "angle of reach"
      << std::setw(20) << "travel angle" << std::setw(24) << "deposit area (m^2)" << std::setw(18) << "time to rest (s)"
      << std::setw(18) << "out of the domain" << "beta   reach at beta(AR0) (m)\n";
  for (const auto& ar : res.perAR) {
    const auto v = ar.nominal.values();
    const auto& st = ar.statistics;
    std::ostringstream a, b;
    a << std::fixed << std::setprecision(2) << ar.AR;
    b << std::fixed << std::setprecision(3) << ar.beta;
    out << std::setw(6) << a.str() << std::setw(22) << pm(v[0], st[0].sd, 0) << std::setw(20) << pm(v[1], st[1].sd, 1)
        << std::setw(20) << pm(v[2], st[2].sd, 1) << std::setw(24) << pm(v[3], st[3].sd, 0) << std::setw(18)
        << pm(v[5], st[5].sd, 0) << std::setw(18) << pm(100.0 * v[6], 100.0 * st[6].sd, 1) + " %" << std::setw(7) << b.str()
        << std::fixed << std::setprecision(0) << ar.fixedBeta.reachLength << std::defaultfloat
        << (ar.notAtRest ? "  (" + std::to_string(ar.notAtRest) + " runs hit t_end still moving)" : "") << "\n";
  }
  out << "values: nominal calibration; ± one standard deviation over the Monte Carlo samples;\n"
      << "reach@beta(AR0): the same run with beta held at the first AR's value (the rest of the AR\n"
      << "effect comes through theta1, theta2, A)\n"
      << res.runs << " runs on " << res.threads << " threads in " << std::setprecision(3) << res.wallSeconds << " s\n";
  const std::string dir = scene.text("output", "dir");
  app::OutputStage stage(dir);
  app::writeCompare2D(stage, base, options, res, record);
  for (const auto& p : stage.commit()) out << "wrote " << p.string() << "\n";
  if (scene.flag("output", "figures") && app::drawFigure("compare2d_figures.py", {dir}, log.err()))
    out << "figures: " << dir << "/compare_exceedance.png, compare_reach.png\n";
  return 0;
}

int runCompareCommand(const SceneOptions& o) {
  std::vector<std::string> sections = app::RunoutScenario::sections();
  sections.push_back("compare");
  const app::Scene scene = app::Scene::load(o.scene, sections, o.overrides);
  const app::RunRecord record(commandLine(), scene.resolvedToml());
  if (app::isRunout2D(scene)) return runCompare2DCommand(scene, record);
  const app::RunoutScenario base = app::buildRunoutScenario(scene);
  const app::CompareOptions options = app::CompareOptions::fromScene(scene);
  app::CommandLog log(std::cout, std::cerr);
  std::ostream& out = log.out();
  log.open(scene.text("output", "dir"), commandLine(), scene.resolvedToml());
  out << "compare: law " << flowrule::frictionLawNames()[static_cast<std::size_t>(base.frictionSpec.kind)]
            << ", calibration " << base.calibration.calibration->source() << "\n"
            << "         d = " << base.model.particleDiameter * 1e3 << " mm, release " << base.release.volume
            << " m^2 per m (max " << base.release.maxDepth() / base.model.particleDiameter << " d), "
            << options.samples << " Monte Carlo samples per AR\n";
  {
    // Every run's bound to t_end_s (most stop at rest ten times sooner): said when it reaches hours.
    const app::RunoutCost& each = base.cost;
    const double runs = static_cast<double>(options.ars.size()) * (options.samples + 2.0);
    if (runs * each.cells * each.steps > 100.0 * app::kReportRunoutCellSteps)
      out << std::setprecision(3) << "         estimated cost: " << runs << " runs of up to " << each.cells * each.steps
          << " cell-steps each if they ran to t_end_s: at most about " << runs * each.seconds() / 3600.0
          << " CPU-h (most runs stop at rest sooner; the progress line gives the measured ETA)\n";
  }
  const app::CompareResult res = app::runCompare(scene, base, options, true);

  const double d = base.model.particleDiameter;
  // Lengths in m with a precision that suits the scene's scale.
  const int prec = base.topography->length() > 100.0 ? 1 : 3;
  out << "\n" << std::left << std::setw(6) << "AR" << std::setw(20) << "runout (m)" << std::setw(20)
            << "deposit length (m)" << std::setw(18) << "max thick (d)" << std::setw(20) << "CoM travel (m)"
            << std::setw(18) << "reach angle (deg)" << std::setw(18) << "time to rest (s)"
            << "beta   runout at beta(AR0) (m)\n";
  for (const auto& ar : res.perAR) {
    const auto v = ar.nominalMetrics.values();
    const auto& st = ar.statistics;
    std::ostringstream a;
    a << std::fixed << std::setprecision(2) << ar.AR;
    std::ostringstream b;
    b << std::fixed << std::setprecision(3) << ar.beta;
    out << std::setw(6) << a.str() << std::setw(20) << pm(v[0], st[0].sd, prec) << std::setw(20)
              << pm(v[1], st[1].sd, prec) << std::setw(18) << pm(v[2] / d, st[2].sd / d, 1) << std::setw(20)
              << pm(v[3], st[3].sd, prec) << std::setw(18) << pm(v[4], st[4].sd, 1) << std::setw(18)
              << pm(v[5], st[5].sd, 2) << std::setw(7) << b.str() << std::fixed << std::setprecision(prec)
              << ar.fixedBetaMetrics.runout << std::defaultfloat
              << (ar.stoppedByEndTime ? "  (" + std::to_string(ar.stoppedByEndTime) + " runs hit t_end still moving)" : "")
              << (ar.lostMass ? "  (" + std::to_string(ar.lostMass) + " runs lost mass off the mesh: runout a lower bound)" : "")
              << "\n";
  }
  out << "values: nominal calibration; ± one standard deviation over the Monte Carlo samples;\n"
            << "runout@beta(AR0): the same run with beta held at the first AR's value (the rest of the AR\n"
            << "effect comes through theta1, theta2, A)\n"
            << res.runs << " runs on " << res.threads << " threads in " << std::setprecision(3) << res.wallSeconds
            << " s\n";
  const std::string dir = scene.text("output", "dir");
  app::OutputStage stage(dir);
  app::writeCompare(stage, base, options, res, record);
  for (const auto& p : stage.commit()) out << "wrote " << p.string() << "\n";
  if (scene.flag("output", "figures") && app::drawFigure("compare_figures.py", {dir}, log.err()))
    out << "figures: " << dir << "/compare_deposits.png, compare_fronts.png, compare_runout.png\n";
  return 0;
}

}  // namespace

void addCompareCommand(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand(
      "compare", "one release for several aspect ratios: runout, deposit, travel, angle of reach and time "
                 "to rest, with Monte Carlo error bars (the runout sections plus [compare])");
  auto o = std::make_shared<SceneOptions>();
  o->add(*cmd);
  cmd->callback([&run, o] { run = [o] { return runCompareCommand(*o); }; });
}

}  // namespace granflow::cli
