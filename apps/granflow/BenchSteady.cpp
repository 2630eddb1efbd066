// granflow bench steady: what a steady-flow measurement's error bar costs, so a user picks a
// fidelity knowingly. One case (spheres, theta = 25 deg, H = 10 d in the paper's 20 d x 5 d
// chute), run with the `fast` and the `paper` presets under the same steady-state test: the
// block-averaged standard error of u against the simulated time averaged and against wall
// time, and the bias of `fast` against `paper` next to its cost.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>

#include "Commands.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/DemScene.hpp"
#include "granflow/app/Figures.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/Progress.hpp"
#include "granflow/app/RunRecord.hpp"

namespace granflow::cli {
namespace {

struct PresetRun {
  std::string preset;
  dem::SteadyResult result;
  double wall = 0.0;  ///< including pluviation
};

int runBenchSteady(const std::string& out, bool quick) {
  const app::RunRecord record(commandLine(), "");
  dem::ChuteSpec spec;
  spec.H = quick ? 5.0 : 10.0;
  if (quick) {
    spec.L = 8.0;
    spec.W = 4.0;
  }
  const dem::Chute chute = dem::buildChute(spec);
  dem::SteadySpec steady;
  steady.thetaDeg = 25.0;
  steady.maxTau = quick ? 10.0 : 600.0;
  steady.trendWindowTau = quick ? 2.0 : 100.0;
  steady.tolerance = quick ? 0.5 : 0.02;
  steady.averageTau = quick ? 3.0 : 200.0;
  steady.sampleIntervalTau = steady.averageTau / 400.0;
  std::cout << "steady flow, spheres, theta = 25 deg, H = " << spec.H << " d, " << chute.flowing()
            << " spheres: the same steady-state test and averaging window (" << steady.averageTau << " tau) for each preset\n";
  std::vector<PresetRun> runs;
  // The cheaper preset first, the reference second (quick: smoke against fast).
  const std::vector<std::string> presets = quick ? std::vector<std::string>{"smoke", "fast"} : std::vector<std::string>{"fast", "paper"};
  for (const std::string& preset : presets) {
    dem::DemSettings s = app::presetSettings(app::fidelityPreset(preset));
    s.box = chute.box;
    PresetRun run;
    run.preset = preset;
    const auto start = std::chrono::steady_clock::now();
    const dem::SettledBed bed = dem::pluviate(chute, s, quick ? 20.0 : 200.0, dem::kRestKePerParticle, app::phaseProgress(preset + ": "));
    run.result = dem::runSteady(chute, bed, s, steady, app::phaseProgress(preset + ": "));
    run.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto& r = run.result;
    std::cout << std::left << std::setw(7) << preset << (r.status == dem::SteadyStatus::Steady ? "steady after " : "NOT steady by ")
              << (r.status == dem::SteadyStatus::Steady ? r.tSteady : steady.maxTau) << " tau: u = " << std::setprecision(4) << r.u.mean
              << " +- " << r.u.stdError << ", h = " << r.h.mean << " +- " << r.h.stdError << "; " << r.wallSeconds << " s wall ("
              << run.wall << " s with pluviation)\n";
    runs.push_back(std::move(run));
  }
  if (quick) std::cout << "(quick: smoke against fast, a tiny box and short windows; the numbers are not physics)\n";
  std::cout << "\nstandard error of u against the averaged time and its wall cost\n"
            << std::setw(8) << "preset" << std::setw(14) << "averaged tau" << std::setw(12) << "wall s" << std::setw(12) << "u"
            << "u_err\n";
  app::CsvWriter csv({"preset", "averaged_tau", "wall_s", "u", "u_err", "h", "h_err"});
  record.write(csv);
  csv.comment("preset 0 = " + presets[0] + ", 1 = " + presets[1] + "; errors are block-averaged standard errors of the time averages");
  for (std::size_t k = 0; k < runs.size(); ++k)
    for (const auto& e : runs[k].result.errorVsTime) {
      std::cout << std::setw(8) << runs[k].preset << std::setw(14) << e.averagedTau << std::setw(12) << e.wallSeconds << std::setw(12)
                << e.u << e.uErr << "\n";
      csv.row({static_cast<double>(k), e.averagedTau, e.wallSeconds, e.u, e.uErr, e.h, e.hErr});
    }
  const auto& f = runs[0].result;
  const auto& p = runs[1].result;
  const bool both = f.status == dem::SteadyStatus::Steady && p.status == dem::SteadyStatus::Steady;
  app::CsvWriter bias({"u_fast", "u_fast_err", "u_paper", "u_paper_err", "bias", "bias_err", "h_bias", "h_bias_err", "wall_fast_s", "wall_paper_s"});
  record.write(bias);
  if (both) {
    const double b = f.u.mean - p.u.mean, be = std::hypot(f.u.stdError, p.u.stdError);
    const double hb = f.h.mean - p.h.mean, hbe = std::hypot(f.h.stdError, p.h.stdError);
    std::cout << "\nbias of " << presets[0] << " against " << presets[1] << ": u " << b << " +- " << be << " (" << 100.0 * b / p.u.mean << " %), h " << hb << " +- "
              << hbe << " d; cost " << runs[0].wall << " s against " << runs[1].wall << " s (" << runs[1].wall / runs[0].wall
              << "x)\n";
    bias.row({f.u.mean, f.u.stdError, p.u.mean, p.u.stdError, b, be, hb, hbe, runs[0].wall, runs[1].wall});
  } else {
    std::cout << "\nno bias: a run was not steady (widen max_tau)\n";
  }
  app::OutputStage stage(out);
  stage.writeText("bench_steady.csv", csv.str());
  stage.writeText("bench_steady_bias.csv", bias.str());
  for (const auto& file : stage.commit()) std::cout << "wrote " << file.string() << "\n";
  if (app::drawFigure("bench_steady_figures.py", {out, presets[0], presets[1]}, std::cerr)) std::cout << "figure: " << out << "/bench_steady.png\n";
  return 0;
}

}  // namespace

void addBenchSteady(CLI::App& bench, Runner& run) {
  auto* cmd = bench.add_subcommand("steady", "error of a steady-flow measurement against simulated and wall time, fast against paper");
  auto out = std::make_shared<std::string>("out/bench_steady");
  auto quick = std::make_shared<bool>(false);
  cmd->add_option("--out", *out, "output directory");
  cmd->add_flag("--quick", *quick, "a few seconds' version (tiny box, smoke and fast presets)");
  cmd->callback([&run, out, quick] { run = [out, quick] { return runBenchSteady(*out, *quick); }; });
}

}  // namespace granflow::cli
