// granflow synth: a synthetic DEM campaign drawn from a calibration, on the paper's Table 1
// grid, with seeded Gaussian noise. For trying the pipeline (synth -> fit) and for tests;
// it is not DEM data. Steady flows use h = H (no dilation) and keep only H >= 1.2 h_stop(theta)
// (the paper keeps H well above h_stop); stopping points use H in {2, 3, 4, 6, 8, 10, 15, 20, 30, 40} d.
#include <cmath>
#include <iostream>
#include <random>

#include "Commands.hpp"
#include "granflow/app/CalibrationIO.hpp"
#include "granflow/app/ContractTables.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"

namespace granflow::cli {
namespace {

struct SynthOptions {
  std::string out, calibration = "embedded";
  unsigned long long seed = 1;
  double thetaNoise = 0.1, uNoise = 0.01;
};

// Paper Table 1 (../shared/reference/table1_steady_runs.csv): slope angles per AR.
struct GridRow { double AR; double theta[5]; };
constexpr GridRow kTable1[] = {
    {1.0, {23, 24, 25, 26, 27}}, {1.1, {24, 25, 26, 27, 28}}, {1.2, {25, 26, 27, 28, 29}},
    {1.3, {28, 29, 30, 31, 32}}, {1.4, {29, 30, 31, 32, 33}}, {1.5, {29, 30, 31, 32, 33}},
    {2.0, {30, 31, 32, 33, 34}}, {2.5, {31, 32, 33, 34, 35}}, {3.0, {31, 32, 33, 34, 35}}};
constexpr double kTable1H[] = {10, 15, 20, 25, 30, 35, 40};
constexpr double kHstopH[] = {2, 3, 4, 6, 8, 10, 15, 20, 30, 40};

int runSynth(const SynthOptions& o) {
  if (!(o.thetaNoise > 0.0 && o.thetaNoise < 5.0)) throw app::InputError("--theta-noise: must be in (0, 5) deg");
  if (!(o.uNoise >= 0.0 && o.uNoise < 0.5)) throw app::InputError("--u-noise: must be in [0, 0.5)");
  const flowrule::Calibration cal = o.calibration == "embedded" ? flowrule::embeddedCalibration()
                                                                : app::readCalibration(o.calibration);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<flowrule::SteadyPoint> steady;
  std::vector<flowrule::HstopPoint> hstop;
  flowrule::FlowRuleOptions rows;
  rows.betaSource = flowrule::BetaSource::Rows;
  for (const auto& row : cal.rows()) {
    const auto rule = cal.at(row.AR, rows);
    const GridRow* grid = nullptr;
    for (const auto& g : kTable1) if (std::fabs(g.AR - row.AR) < 1e-9) grid = &g;
    for (double H : kHstopH)
      hstop.push_back({row.AR, H, row.curve().thetaStopDeg(H) + o.thetaNoise * unit(rng), o.thetaNoise});
    if (!grid) continue;  // no Table 1 angles for this AR: stopping points only
    for (double theta : grid->theta)
      for (double H : kTable1H) {
        const double hs = rule.hstop(theta);
        if (!(H >= 1.2 * hs)) continue;
        const double fr = rule.beta() * H / hs - rule.gamma();
        const double u = fr * std::sqrt(H) * (1.0 + o.uNoise * unit(rng));
        steady.push_back({row.AR, theta, H, H, u, 0.0, o.uNoise * fr * std::sqrt(H)});
      }
  }
  app::OutputStage stage(o.out);
  const std::string note = "SYNTHETIC campaign from " + cal.source() + " (granflow synth, seed " +
                           std::to_string(o.seed) + "): not DEM data";
  const app::RunRecord record(commandLine(), "");
  stage.writeText("steady.csv", app::steadyTableCsv(steady, note, &record));
  stage.writeText("hstop.csv", app::hstopTableCsv(hstop, note, &record));
  for (const auto& p : stage.commit()) std::cout << "wrote " << p.string() << "\n";
  std::cout << steady.size() << " steady flows, " << hstop.size() << " stopping points\n";
  return 0;
}

}  // namespace

void addSynthCommand(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("synth", "write a synthetic (noisy) campaign drawn from a calibration, "
                                          "to try `granflow fit` (not DEM data)");
  auto o = std::make_shared<SynthOptions>();
  cmd->add_option("--out", o->out, "output directory (steady.csv, hstop.csv)")->required();
  cmd->add_option("--calibration", o->calibration, "\"embedded\" or a calibration.csv/.h5");
  // The scene's seeds are integers in [0, 1e18]; a negative number is no seed (unsigned parsing would wrap it).
  cmd->add_option("--seed", o->seed, "random seed in [0, 1e18] (default 1)")->check(CLI::Range(0.0, 1e18));
  cmd->add_option("--theta-noise", o->thetaNoise, "standard deviation of theta_stop [deg] (default 0.1)");
  cmd->add_option("--u-noise", o->uNoise, "relative standard deviation of u [-] (default 0.01)");
  cmd->callback([&run, o] { run = [o] { return runSynth(*o); }; });
}

}  // namespace granflow::cli
