// granflow bench dem: throughput of the engine on the paper's chute (spheres; AR = 3 rods,
// compare LAMMPS fix rigid/small: ~1.23e6 rod-steps/s on one core for 3850 rods at H = 40 d) (paper contact
// parameters, L = 20 d, W = 5 d, H = 20 d and 40 d) in dense flow reached from a random start:
// rained and settled with the fast preset, then switched to the paper's parameters, tilted to
// 25 deg and flowed before timing. Compare: LAMMPS gran/hooke/history on one core (DESIGN 2),
// ~1.3e7 atom-steps/s at H = 20 d, ~8e6 on a close variant at H = 40 d.
#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <iomanip>
#include <iostream>

#include "Commands.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/dem/Chute.hpp"
#include "granflow/dem/ChuteProtocols.hpp"
#include "granflow/dem/DemEngine.hpp"

#include <omp.h>

namespace granflow::cli {
namespace {

struct DemBenchRow {
  double ar = 1.0;
  std::size_t bodies = 0;  ///< flowing particles (spheres or rods)
  double H = 0.0;
  int threads = 1;
  std::size_t atoms = 0;
  double rate = 0.0, bestRate = 0.0, wallPerTau = 0.0, u = 0.0;
};

/// Extreme case at full size: the 60 deg acceleration phase, paper parameters.
struct DemExtremeRow {
  double H = 0.0;
  std::size_t atoms = 0;
  double tau = 0.0, maxOverlap = 0.0, maxKePerParticle = 0.0, finalKePerParticle = 0.0, wall = 0.0;
};

dem::DemSettings fastSettings(const dem::Chute& chute) {
  dem::DemSettings fast;
  fast.box = chute.box;
  fast.contact.kn = fast.contact.kt = 2e5;
  fast.dt = 1.2e-4;
  fast.lossBelowZ = -1.6;
  return fast;
}

/// Rained and settled with the fast preset (the h_stop/steady pluviation; at most maxTau).
dem::SettledBed settledChute(const dem::Chute& chute, double maxTau = 96.0) {
  return dem::pluviate(chute, fastSettings(chute), maxTau, 1e-5);
}

dem::DemSettings paperSettings(const dem::Chute& chute, double thetaDeg) {
  dem::DemSettings paper = fastSettings(chute);
  paper.contact = dem::ContactLaw{};
  paper.dt = 6.26e-5;
  paper.gravity = dem::tiltedGravity(thetaDeg);
  return paper;
}

double seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<DemBenchRow> benchChute(double ar, double H, double flowTau, long timedSteps, int repeats, bool quick) {
  dem::ChuteSpec spec;
  spec.H = H;
  spec.aspectRatio = ar;
  if (quick && ar > 1.0) {
    spec.L = 5.0;
    spec.W = 3.0;
  }
  const dem::Chute chute = dem::buildChute(spec);
  dem::DemSettings paper = paperSettings(chute, ar > 1.0 ? 35.0 : 25.0);  // rods need a steeper slope to flow
  paper.parallelPairThreshold = 0;  // measure the threaded pair loop as it is
  const dem::SettledBed bed = settledChute(chute, quick ? 10.0 : 96.0);
  auto engine = dem::startEngine(bed.particles, bed.bodies, paper);
  dem::DemEngine& e = *engine;
  e.run(static_cast<long>(flowTau / paper.dt));
  std::vector<DemBenchRow> rows;
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    e.setParallelPairThreshold(threads == 1 ? std::numeric_limits<long>::max() : 0);
    // This machine's timings vary by up to 30 % run to run (shared host): the median of the
    // repeats is the number to quote, the best one the machine's capability.
    std::vector<double> walls;
    for (int r = 0; r < repeats; ++r) {
      const auto start = std::chrono::steady_clock::now();
      e.run(timedSteps);
      walls.push_back(seconds(start));
    }
    std::sort(walls.begin(), walls.end());
    DemBenchRow row;
    row.ar = ar;
    row.bodies = chute.flowing();
    row.H = H;
    row.threads = threads;
    row.atoms = e.particles().size();
    const double work = static_cast<double>(row.atoms) * static_cast<double>(timedSteps);
    row.rate = work / walls[walls.size() / 2];
    row.bestRate = work / walls.front();
    row.wallPerTau = walls[walls.size() / 2] / (static_cast<double>(timedSteps) * paper.dt);
    row.u = dem::meanVelocity(chute, e);
    rows.push_back(row);
  }
  omp_set_num_threads(saved);
  return rows;
}

/// From a settled bed, 16 tau at 60 deg (the hstop protocol's acceleration phase) with the
/// paper's parameters: no particle lost, overlaps within the limit, energy bounded (the
/// layer accelerates, so KE grows; bounded means finite and below free fall's g t^2 / 2).
DemExtremeRow extremeChute(double H, double tau) {
  dem::ChuteSpec spec;
  spec.H = H;
  const dem::Chute chute = dem::buildChute(spec);
  const dem::DemSettings paper = paperSettings(chute, 60.0);
  const auto start = std::chrono::steady_clock::now();
  const dem::SettledBed bed = settledChute(chute);
  dem::DemEngine e(bed.particles, paper);
  DemExtremeRow row;
  row.H = H;
  row.atoms = e.particles().size();
  row.tau = tau;
  const double n = static_cast<double>(chute.flowing());
  const long chunk = 1000, chunks = static_cast<long>(tau / paper.dt) / chunk;
  for (long k = 0; k < chunks; ++k) {
    e.run(chunk);  // throws on a lost particle, a NaN or an overlap beyond the limit
    row.maxOverlap = std::max(row.maxOverlap, e.maxOverlapSeen());
    row.maxKePerParticle = std::max(row.maxKePerParticle, e.kineticEnergy() / n);
  }
  row.finalKePerParticle = e.kineticEnergy() / n;
  row.wall = seconds(start);
  return row;
}

int runBenchDem(const std::string& out, bool quick) {
  const app::RunRecord record(commandLine(), "");
  std::cout << "the paper's chute (20 x 5 particle lengths), paper contact parameters (k_n = 7.5e5 m g/d, dt = 6.26e-5 tau), "
               "spheres at 25 deg and AR 3 rods at 35 deg from a settled bed, 1 and 2 threads (OpenMP pair loop; the "
               "integration and neighbour updates are serial); median and best of the repeats, in sphere-steps/s\n"
            << std::left << std::setw(6) << "AR" << std::setw(8) << "H (d)" << std::setw(9) << "threads" << std::setw(9) << "bodies"
            << std::setw(10) << "spheres" << std::setw(15) << "sphere-steps/s" << std::setw(13) << "best" << std::setw(15)
            << "body-steps/s" << std::setw(15) << "wall s per tau" << "mean u (sqrt(gd))\n";
  std::vector<DemBenchRow> rows;
  struct Case { double ar, H; };
  const std::vector<Case> cases = quick ? std::vector<Case>{{1.0, 4.0}, {3.0, 3.0}} : std::vector<Case>{{1.0, 20.0}, {1.0, 40.0}, {3.0, 40.0}};
  for (const auto& c : cases) {
    for (const auto& r : benchChute(c.ar, c.H, quick ? 0.2 : 10.0, quick ? 200 : (c.ar > 1.0 ? 1000 : 4000), quick ? 3 : 7, quick)) {
      rows.push_back(r);
      const double bodyRate = r.rate * static_cast<double>(r.bodies) / static_cast<double>(r.atoms);
      std::cout << std::setw(6) << r.ar << std::setw(8) << r.H << std::setw(9) << r.threads << std::setw(9) << r.bodies << std::setw(10)
                << r.atoms << std::setw(15) << std::setprecision(3) << r.rate << std::setw(13) << r.bestRate << std::setw(15) << bodyRate
                << std::setw(15) << r.wallPerTau << r.u << "\n";
    }
  }
  std::cout << (quick ? "\nextreme case, quick size (H = 2 d, 0.5 tau)" : "\nextreme cases at full size (H = 2 d and 40 d, 16 tau)")
            << ": a settled bed, then the 60 deg acceleration phase with the paper's parameters "
               "(a lost particle, a NaN or an overlap beyond 5 % of d would stop the bench with an error)\n"
            << std::setw(8) << "H (d)" << std::setw(10) << "atoms" << std::setw(10) << "tau" << std::setw(14) << "max overlap"
            << std::setw(18) << "max KE/n (mgd)" << std::setw(18) << "final KE/n" << "wall s\n";
  std::vector<DemExtremeRow> extremes;
  for (double H : quick ? std::vector<double>{2.0} : std::vector<double>{2.0, 40.0}) {
    const auto r = extremeChute(H, quick ? 0.5 : 16.0);
    extremes.push_back(r);
    std::cout << std::setw(8) << r.H << std::setw(10) << r.atoms << std::setw(10) << r.tau << std::setw(14) << r.maxOverlap << std::setw(18)
              << r.maxKePerParticle << std::setw(18) << r.finalKePerParticle << r.wall << "\n";
  }
  app::OutputStage stage(out);
  app::CsvWriter csv({"AR", "H", "threads", "bodies", "atoms", "atom_steps_per_s", "best_atom_steps_per_s", "wall_s_per_tau", "u"});
  record.write(csv);
  csv.comment("atoms: every sphere, base and rods' sub-spheres included; bodies: flowing spheres or rods");
  for (const auto& r : rows)
    csv.row({r.ar, r.H, static_cast<double>(r.threads), static_cast<double>(r.bodies), static_cast<double>(r.atoms), r.rate, r.bestRate,
             r.wallPerTau, r.u});
  stage.writeText("bench_dem.csv", csv.str());
  app::CsvWriter ext({"H", "atoms", "tau", "max_overlap", "max_ke_per_particle", "final_ke_per_particle", "wall_s"});
  record.write(ext);
  for (const auto& r : extremes)
    ext.row({r.H, static_cast<double>(r.atoms), r.tau, r.maxOverlap, r.maxKePerParticle, r.finalKePerParticle, r.wall});
  stage.writeText("bench_dem_extremes.csv", ext.str());
  for (const auto& p : stage.commit()) std::cout << "wrote " << p.string() << "\n";
  return 0;
}

}  // namespace

void addBenchDem(CLI::App& bench, Runner& run) {
  auto* cmd = bench.add_subcommand("dem", "throughput of the DEM engine on the paper's chute (spheres, AR 3 rods), extreme cases");
  auto out = std::make_shared<std::string>("out/bench_dem");
  auto quick = std::make_shared<bool>(false);
  cmd->add_option("--out", *out, "output directory");
  cmd->add_flag("--quick", *quick, "a few seconds' version (spheres at H = 4 d, a small box of rods)");
  cmd->callback([&run, out, quick] { run = [out, quick] { return runBenchDem(*out, *quick); }; });
}

}  // namespace granflow::cli
