// granflow bench dem: throughput of the sphere engine on the paper's chute (paper contact
// parameters, L = 20 d, W = 5 d, H = 20 d and 40 d) in dense flow reached from a random start:
// rained and settled with the fast preset, then switched to the paper's parameters, tilted to
// 25 deg and flowed before timing. Compare: LAMMPS gran/hooke/history on one core (DESIGN 2),
// ~1.3e7 atom-steps/s at H = 20 d, ~8e6 on a close variant at H = 40 d.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>

#include "Commands.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/dem/Chute.hpp"
#include "granflow/dem/DemEngine.hpp"

#include <omp.h>

namespace granflow::cli {
namespace {

struct DemBenchRow {
  double H = 0.0;
  int threads = 1;
  std::size_t atoms = 0;
  double rate = 0.0, wallPerTau = 0.0, u = 0.0;
};

std::vector<DemBenchRow> benchChute(double H, double flowTau, long timedSteps) {
  dem::ChuteSpec spec;
  spec.H = H;
  const dem::Chute chute = dem::buildChute(spec);
  dem::DemSettings fast;
  fast.box = chute.box;
  fast.contact.kn = fast.contact.kt = 2e5;
  fast.dt = 1.2e-4;
  fast.lossBelowZ = -1.6;
  dem::DemEngine settle(chute.particles, fast);
  for (int k = 0; k < 400; ++k) {  // at most 96 tau
    settle.run(2000);
    if (settle.kineticEnergy() / static_cast<double>(chute.flowing()) < 1e-5) break;
  }
  dem::DemSettings paper = fast;
  paper.contact = dem::ContactLaw{};
  paper.dt = 6.26e-5;
  paper.gravity = dem::tiltedGravity(25.0);
  paper.parallelPairThreshold = 0;  // measure the threaded pair loop as it is
  dem::DemEngine e(settle.particles(), paper);
  e.run(static_cast<long>(flowTau / paper.dt));
  std::vector<DemBenchRow> rows;
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    const auto start = std::chrono::steady_clock::now();
    e.run(timedSteps);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    DemBenchRow r;
    r.H = H;
    r.threads = threads;
    r.atoms = e.particles().size();
    r.rate = static_cast<double>(r.atoms) * static_cast<double>(timedSteps) / wall;
    r.wallPerTau = wall / (static_cast<double>(timedSteps) * paper.dt);
    r.u = dem::meanVelocity(chute, e.particles());
    rows.push_back(r);
  }
  omp_set_num_threads(saved);
  return rows;
}

int runBenchDem(const std::string& out, bool quick) {
  const app::RunRecord record(commandLine(), "");
  std::cout << "sphere chute, paper contact parameters (k_n = 7.5e5 m g/d, dt = 6.26e-5 tau), theta = 25 deg, "
               "1 and 2 threads (OpenMP pair loop; the integration and neighbour updates are serial)\n"
            << std::left << std::setw(8) << "H (d)" << std::setw(9) << "threads" << std::setw(10) << "atoms" << std::setw(18) << "atom-steps/s"
            << std::setw(18) << "wall s per tau" << "mean u (sqrt(gd))\n";
  std::vector<DemBenchRow> rows;
  for (double H : quick ? std::vector<double>{4.0} : std::vector<double>{20.0, 40.0}) {
    for (const auto& r : benchChute(H, quick ? 0.2 : 10.0, quick ? 500 : 20000)) {
      rows.push_back(r);
      std::cout << std::setw(8) << r.H << std::setw(9) << r.threads << std::setw(10) << r.atoms << std::setw(18) << std::setprecision(3) << r.rate
              << std::setw(18) << r.wallPerTau << r.u << "\n";
    }
  }
  app::OutputStage stage(out);
  app::CsvWriter csv({"H", "threads", "atoms", "atom_steps_per_s", "wall_s_per_tau", "u"});
  record.write(csv);
  for (const auto& r : rows) csv.row({r.H, static_cast<double>(r.threads), static_cast<double>(r.atoms), r.rate, r.wallPerTau, r.u});
  stage.writeText("bench_dem.csv", csv.str());
  for (const auto& p : stage.commit()) std::cout << "wrote " << p.string() << "\n";
  return 0;
}

}  // namespace

void addBenchDem(CLI::App& bench, Runner& run) {
  auto* cmd = bench.add_subcommand("dem", "throughput of the sphere DEM engine on the paper's chute");
  auto out = std::make_shared<std::string>("out/bench_dem");
  auto quick = std::make_shared<bool>(false);
  cmd->add_option("--out", *out, "output directory");
  cmd->add_flag("--quick", *quick, "a few seconds' version (H = 4 d)");
  cmd->callback([&run, out, quick] { run = [out, quick] { return runBenchDem(*out, *quick); }; });
}

}  // namespace granflow::cli
