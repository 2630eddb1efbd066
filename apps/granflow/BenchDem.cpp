// granflow bench dem: throughput of the engine on the paper's chute (spheres, and AR 3 rods in
// the LAMMPS reference's box) with the paper's contact parameters, L = 20 d, W = 5 d,
// H = 20 d and 40 d, in dense flow reached from a random start: rained and settled with the
// fast preset, switched to the paper's parameters, a quarter of the 60 deg phase, then flowed
// at 25 deg (rods 35 deg) before timing. Compare: LAMMPS gran/hooke/history on one core
// (docs/physics.md §2), ~1.3e7 atom-steps/s at H = 20 d, ~8e6 on a close variant at H = 40 d, fix
// rigid/small ~1.23e6 rod-steps/s for 3850 AR 3 rods at H = 40 d; --lammps runs LAMMPS on the
// bench's own state beside it.
#include <algorithm>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <stdlib.h>
#include <chrono>
#include <limits>
#include <cmath>
#include <iomanip>
#include <fstream>
#include <iostream>
#include <sstream>

#include "Commands.hpp"
#include "granflow/app/CheckpointEngine.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/FidelityPresets.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/LammpsDeck.hpp"
#include "granflow/app/Progress.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/Subprocess.hpp"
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
  double stepsPerListBuild = 0.0;  ///< over this row's repeats (inf: no build)
  /// Timed steps per build of one part's near list (the force loop runs one part per thread of
  /// the row; inf: none, or near lists off).
  double stepsPerNearBuild = 0.0;
  /// The same state run by LAMMPS on as many MPI ranks as this row's threads (--lammps; more
  /// than one rank needs `mpirun`); 0: not run.
  double lammpsRate = 0.0, lammpsBest = 0.0;
  /// Median over the repeats of (this repeat's rate / the LAMMPS run right after it): the
  /// host's speed drifts within minutes, and adjacent runs share its state.
  double pairedRatio = 0.0;
};

/// LAMMPS on the engine's current state (--lammps): the deck written once into a temporary
/// directory, each call one `lmp` process (or `mpirun -np R lmp`) timing `steps` steps (its
/// "Loop time", setup excluded).
class LammpsRunner {
 public:
  LammpsRunner(const dem::DemEngine& e, long steps, const std::string& label) : steps_(steps), atoms_(e.particles().size()) {
    namespace fs = std::filesystem;
    std::string pattern = (fs::temp_directory_path() / ("granflow-lammps-" + label + "-XXXXXX")).string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary directory for LAMMPS");
    dir_ = pattern;
    // The engine's own skin; LAMMPS ran no faster here with 0.2 or 0.3 d, nor with newton on.
    deck_ = app::lammpsChuteDeck(e, steps, e.settings().skin, false);
    std::ofstream(dir_ / "chute.data") << deck_.data;
    std::ofstream(dir_ / "in.chute") << deck_.input;
  }
  ~LammpsRunner() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  LammpsRunner(const LammpsRunner&) = delete;
  LammpsRunner& operator=(const LammpsRunner&) = delete;
  /// atom-steps/s of one run on `ranks` MPI ranks; throws if LAMMPS fails.
  double run(int ranks = 1) const {
    std::vector<std::string> argv = {"lmp", "-in", "in.chute", "-log", "log.lammps", "-screen", "none"};
    if (ranks > 1) argv.insert(argv.begin(), {"mpirun", "-np", std::to_string(ranks)});
    // OpenMPI refuses root unless told (CI and containers run as root).
    const int status = app::runProcess(argv, {{{"OMP_NUM_THREADS", "1"}, {"OMPI_ALLOW_RUN_AS_ROOT", "1"}, {"OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1"}},
                                              false, true, dir_.string(), 0.0});
    std::ifstream log(dir_ / "log.lammps");
    std::stringstream text;
    text << log.rdbuf();
    const auto loop = app::lammpsLoopSeconds(text.str());
    if (status != 0 || !loop || *loop <= 0.0) {
      std::string errors;  // the directory goes with this runner: quote LAMMPS's own words
      std::istringstream lines(text.str());
      for (std::string line; std::getline(lines, line);)
        if (line.find("ERROR") != std::string::npos) errors += "\n  " + line;
      throw std::runtime_error("LAMMPS failed (exit " + std::to_string(status) + ", " + std::to_string(ranks) + " rank(s)) on the deck written as " +
                               (dir_ / "in.chute").string() + errors);
    }
    return static_cast<double>(atoms_) * static_cast<double>(steps_) / *loop;
  }
  const app::LammpsDeck& deck() const { return deck_; }

 private:
  std::filesystem::path dir_;
  app::LammpsDeck deck_;
  long steps_;
  std::size_t atoms_;
};

/// Extreme case at full size: the 60 deg acceleration phase, paper parameters.
struct DemExtremeRow {
  double ar = 1.0, H = 0.0;
  std::size_t atoms = 0;
  double tau = 0.0, maxOverlap = 0.0, maxKePerParticle = 0.0, finalKePerParticle = 0.0, wall = 0.0;
};

dem::DemSettings fastSettings(const dem::Chute& chute) {
  dem::DemSettings fast = app::presetSettings(app::fidelityPreset("fast"));
  fast.box = chute.box;
  // The bench's yardstick state was first built and timed with dt = 1.2e-4 (the preset's is
  // 1.21e-4); it stays so that every timing since compares (#16: the yardstick is fixed).
  fast.dt = 1.2e-4;
  return fast;
}

/// Rained and settled with the fast preset (the h_stop/steady pluviation; at most maxTau).
dem::SettledBed settledChute(const dem::Chute& chute, double maxTau = 96.0) {
  return dem::pluviate(chute, fastSettings(chute), maxTau, 1e-5);
}

dem::DemSettings paperSettings(const dem::Chute& chute, double thetaDeg) {
  dem::DemSettings paper = app::presetSettings(app::fidelityPreset("paper"));
  paper.box = chute.box;
  paper.gravity = dem::tiltedGravity(thetaDeg);
  return paper;
}

double seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// A chute of the paper's shape (a small box of rods for --quick), rained and settled once and
/// shared by the throughput and the extreme-case rows.
struct BenchBed {
  dem::Chute chute;
  dem::SettledBed bed;
  double ar = 1.0, H = 0.0, settleWall = 0.0;
};

BenchBed benchBed(double ar, double H, bool quick) {
  dem::ChuteSpec spec;
  spec.H = H;
  spec.aspectRatio = ar;
  if (ar > 1.0) {
    // The box of the LAMMPS reference (fix rigid/small, 3850 rods in 20 d x 5 d at H = 40 d),
    // so rod-steps/s compare at the same size; L and W are in rod lengths. The paper's 20 x 5
    // rod lengths hold 4.3 times more rods (16 500 at H = 40 d).
    const double la = dem::makeRodShape(ar).length;
    spec.L = quick ? 5.0 : 20.0 / la;
    spec.W = quick ? 3.0 : 5.0 / la;
  }
  const auto start = std::chrono::steady_clock::now();
  dem::Chute chute = dem::buildChute(spec);
  dem::SettledBed bed = settledChute(chute, quick ? 10.0 : 96.0);
  return {std::move(chute), std::move(bed), ar, H, seconds(start)};
}

/// The bench's yardstick state: from the settled bed, dense flow as the protocols see it. A short
/// 60 deg phase (a quarter of the hstop protocol's 16 tau) sets the layer moving, then flowTau
/// at 25 deg (rods 35 deg: they need a steeper slope to flow). From rest at the angle the layer
/// only creeps for tens of tau (u = 0.67 after 10 tau at 25 deg, H = 20 d).
std::unique_ptr<dem::DemEngine> flowingBed(const BenchBed& b, double flowTau) {
  const dem::DemSettings paper = paperSettings(b.chute, 60.0);
  auto engine = dem::startEngine(b.bed.particles, b.bed.bodies, paper);
  engine->run(static_cast<long>(flowTau / 4.0 / paper.dt));
  engine->setGravity(dem::tiltedGravity(b.ar > 1.0 ? 35.0 : 25.0));
  engine->run(static_cast<long>(flowTau / paper.dt));
  return engine;
}

/// Throughput rows of the engine's state at 1 .. maxThreads threads, the flow continuing through
/// the repeats; with `lammps` non-null, LAMMPS runs the same state for the same steps after each
/// repeat of t threads on t MPI ranks (t <= lammpsRanks; interleaved, so both see the machine's
/// state) and its deck is kept in `lammps`.
std::vector<DemBenchRow> benchEngine(dem::DemEngine& e, const dem::Chute& chute, double ar, double H, long timedSteps, int repeats,
                                     int maxThreads, app::LammpsDeck* lammps = nullptr, int lammpsRanks = 1) {
  const double dt = e.settings().dt;
  std::vector<DemBenchRow> rows;
  const int saved = omp_get_max_threads();
  std::ostringstream label;
  label << "bench dem AR " << ar << ", H = " << H << " d";
  app::Progress progress(label.str(), static_cast<double>(maxThreads * repeats), "timed repeats");
  // The thread counts take turns within each repeat (1, 2, ..., 1, 2, ...), so that each row sees
  // the same stretch of the host's speed (it drifts by 20-30 % within minutes) and of the flow.
  std::optional<LammpsRunner> reference;
  if (lammps) {
    std::ostringstream tag;
    tag << "ar" << ar << "-H" << H;
    reference.emplace(e, timedSteps, tag.str());
    *lammps = reference->deck();
  }
  const std::size_t counts = static_cast<std::size_t>(maxThreads);
  std::vector<std::vector<double>> walls(counts);
  std::vector<std::vector<double>> lammpsRates(counts), ratios(counts);
  std::vector<double> speeds(counts, 0.0);
  std::vector<long> builds(counts, 0), nearBuilds(counts, 0);
  const double work = static_cast<double>(e.particles().size()) * static_cast<double>(timedSteps);
  for (int r = 0; r < repeats; ++r) {
    for (int threads = 1; threads <= maxThreads; ++threads) {
      omp_set_num_threads(threads);
      e.setParallelPairThreshold(threads == 1 ? std::numeric_limits<long>::max() : 0);
      const auto start = std::chrono::steady_clock::now();
      const long builtBefore = e.neighbors().rebuilds(), nearBefore = e.nearListBuilds();
      e.run(timedSteps);
      const double wall = seconds(start);
      builds[static_cast<std::size_t>(threads - 1)] += e.neighbors().rebuilds() - builtBefore;
      nearBuilds[static_cast<std::size_t>(threads - 1)] += e.nearListBuilds() - nearBefore;
      walls[static_cast<std::size_t>(threads - 1)].push_back(wall);
      speeds[static_cast<std::size_t>(threads - 1)] += dem::meanVelocity(chute, e) / repeats;
      const std::size_t c = static_cast<std::size_t>(threads - 1);
      if (reference && threads <= lammpsRanks) {
        lammpsRates[c].push_back(reference->run(threads));
        ratios[c].push_back(work / wall / lammpsRates[c].back());
      }
      std::ostringstream now;
      now << threads << " thread(s): " << std::setprecision(3) << work / wall << " sphere-steps/s";
      progress.update(static_cast<double>(r * maxThreads + threads), now.str());
    }
  }
  for (int threads = 1; threads <= maxThreads; ++threads) {
    std::vector<double>& w = walls[static_cast<std::size_t>(threads - 1)];
    std::sort(w.begin(), w.end());
    DemBenchRow row;
    row.ar = ar;
    row.bodies = chute.flowing();
    row.H = H;
    row.threads = threads;
    row.atoms = e.particles().size();
    row.rate = work / w[w.size() / 2];
    row.bestRate = work / w.front();
    row.wallPerTau = w[w.size() / 2] / (static_cast<double>(timedSteps) * dt);
    row.u = speeds[static_cast<std::size_t>(threads - 1)];  // mean over its repeats
    const long nb = builds[static_cast<std::size_t>(threads - 1)];
    const double steps = static_cast<double>(timedSteps) * repeats;
    row.stepsPerListBuild = nb > 0 ? steps / static_cast<double>(nb) : std::numeric_limits<double>::infinity();
    const long nn = nearBuilds[static_cast<std::size_t>(threads - 1)];
    row.stepsPerNearBuild = nn > 0 ? steps * threads / static_cast<double>(nn) : std::numeric_limits<double>::infinity();
    std::vector<double>& lr = lammpsRates[static_cast<std::size_t>(threads - 1)];
    std::vector<double>& ratio = ratios[static_cast<std::size_t>(threads - 1)];
    if (!lr.empty()) {
      std::sort(lr.begin(), lr.end());
      std::sort(ratio.begin(), ratio.end());
      row.lammpsRate = lr[lr.size() / 2];
      row.lammpsBest = lr.back();
      row.pairedRatio = ratio[ratio.size() / 2];
    }
    rows.push_back(row);
  }
  omp_set_num_threads(saved);
  return rows;
}

/// From a settled bed, 16 tau at 60 deg (the hstop protocol's acceleration phase) with the
/// paper's parameters: no particle lost, overlaps within the limit, energy bounded (the
/// layer accelerates, so KE grows; bounded means finite and below free fall's g t^2 / 2).
DemExtremeRow extremeChute(const BenchBed& b, double tau) {
  const dem::Chute& chute = b.chute;
  const dem::DemSettings paper = paperSettings(chute, 60.0);
  const auto start = std::chrono::steady_clock::now();
  auto engine = dem::startEngine(b.bed.particles, b.bed.bodies, paper);
  dem::DemEngine& e = *engine;
  DemExtremeRow row;
  row.ar = b.ar;
  row.H = b.H;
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
  row.wall = seconds(start) + b.settleWall;
  return row;
}

void printRowHeader(bool lammps) {
  std::cout << std::left << std::setw(6) << "AR" << std::setw(8) << "H (d)" << std::setw(9) << "threads" << std::setw(9) << "bodies"
            << std::setw(10) << "spheres" << std::setw(15) << "sphere-steps/s" << std::setw(13) << "best" << std::setw(15)
            << "body-steps/s" << std::setw(15) << "wall s per tau" << std::setw(19) << "mean u (sqrt(gd))" << std::setw(17) << "steps per list" << std::setw(17) << "per near list"
            << (lammps ? "LAMMPS same state, as many MPI ranks as threads: sphere-steps/s, best, ours/LAMMPS (median of the paired repeats)" : "") << std::endl;
}

void printRow(const DemBenchRow& r) {
  const double bodyRate = r.rate * static_cast<double>(r.bodies) / static_cast<double>(r.atoms);
  std::cout << std::setw(6) << r.ar << std::setw(8) << r.H << std::setw(9) << r.threads << std::setw(9) << r.bodies << std::setw(10)
            << r.atoms << std::setw(15) << r.rate << std::setw(13) << r.bestRate << std::setw(15) << bodyRate
            << std::setw(15) << r.wallPerTau << std::setw(19) << r.u << std::setw(17) << r.stepsPerListBuild
            << std::setw(17) << r.stepsPerNearBuild;
  if (r.lammpsRate > 0.0) std::cout << r.lammpsRate << ", " << r.lammpsBest << ", " << r.pairedRatio;
  std::cout << std::endl;
}

/// Timed steps per repeat, by kind of particle: each repeat costs about as much as the next.
long timedStepsFor(const dem::Chute& chute) { return chute.bodies ? 1000 : 4000; }

int runBenchDem(const std::string& out, bool quick, const std::string& part, bool lammps, int maxThreads, const std::string& from) {
  const app::RunRecord record(commandLine(), "");
  const bool spheres = from.empty() && (part == "all" || part == "spheres"), rods = from.empty() && (part == "all" || part == "rods"),
             extremes = from.empty() && (part == "all" || part == "extremes");
  std::cout << std::left << std::setprecision(3);
  std::vector<DemBenchRow> rows;
  std::vector<DemExtremeRow> extremeRows;
  struct Case { double ar, H; };
  std::vector<Case> cases;
  if (lammps && !app::onPath("lmp"))
    throw app::InputError("granflow bench dem --lammps: `lmp` is not on PATH (Debian: apt-get install lammps)");
  const int lammpsRanks = app::onPath("mpirun") ? maxThreads : 1;
  if (lammps && maxThreads > 1 && lammpsRanks == 1)
    std::cout << "note: `mpirun` is not on PATH, so LAMMPS runs on one rank only (Debian: apt-get install openmpi-bin)\n";
  std::vector<std::pair<std::string, app::LammpsDeck>> decks;
  std::string stateNote;
  if (!from.empty()) {
    app::CheckpointEngine c = app::continueCheckpoint(from);
    dem::DemEngine& e = *c.engine;
    const double ar = c.chute.shape.aspectRatio;
    std::ostringstream state;
    state << std::setprecision(4) << "state: " << c.file.string() << " (" << c.where << ", t = " << e.time() << " tau, mean u = "
          << dem::meanVelocity(c.chute, e) << " sqrt(gd), settled H = " << c.settledH << " d, dt = " << e.settings().dt
          << " tau), continued as its run would continue it";
    stateNote = state.str();
    std::cout << stateNote << "; 1 to --threads threads taking turns within each repeat, " << timedStepsFor(c.chute)
              << " steps per repeat; median and best of the repeats, in sphere-steps/s\n";
    printRowHeader(lammps);
    app::LammpsDeck deck;
    for (const auto& r : benchEngine(e, c.chute, ar, c.settledH, timedStepsFor(c.chute), 11, maxThreads, lammps ? &deck : nullptr,
                                         lammpsRanks)) {
      rows.push_back(r);
      printRow(r);
    }
    if (lammps) decks.emplace_back("lammps_from_checkpoint", std::move(deck));
  }
  if (spheres)
    for (double H : quick ? std::vector<double>{4.0} : std::vector<double>{20.0, 40.0}) cases.push_back({1.0, H});
  if (rods) cases.push_back(quick ? Case{3.0, 3.0} : Case{3.0, 40.0});
  if (!cases.empty())
    std::cout << "the paper's chute (spheres: 20 d x 5 d; rods: the LAMMPS reference's 20 d x 5 d), paper contact parameters (k_n = 7.5e5 m g/d, dt = 6.26e-5 tau), "
                 "spheres at 25 deg and AR 3 rods at 35 deg in dense flow (a settled bed, 2.5 tau at 60 deg, 10 tau at the angle), 1 to --threads threads (spheres: the whole step on "
                 "threads, owner computes; rods: the force loop and the rigid-body update over ranges of bodies), the thread counts taking turns "
                 "within each repeat; median and best of the repeats, in sphere-steps/s\n";
  if (!cases.empty()) printRowHeader(lammps);
  for (const auto& c : cases) {
    const BenchBed bed = benchBed(c.ar, c.H, quick);
    app::LammpsDeck deck;
    auto engine = flowingBed(bed, quick ? 0.2 : 10.0);
    for (const auto& r : benchEngine(*engine, bed.chute, c.ar, c.H, quick ? 200 : timedStepsFor(bed.chute), quick ? 3 : 11, maxThreads,
                                     lammps ? &deck : nullptr, lammpsRanks)) {
      rows.push_back(r);
      printRow(r);
    }
    if (lammps) {
      std::ostringstream name;
      name << "lammps_ar" << c.ar << "_H" << c.H;
      decks.emplace_back(name.str(), std::move(deck));
    }
    // The rods' extreme case (AR 3, H = 40 d through the 60 deg phase) reuses this bed.
    if (c.ar > 1.0) extremeRows.push_back(extremeChute(bed, quick ? 0.5 : 16.0));
  }
  if (!extremeRows.empty() || extremes) {
    if (extremes)
      for (double H : quick ? std::vector<double>{2.0} : std::vector<double>{2.0, 40.0})
        extremeRows.push_back(extremeChute(benchBed(1.0, H, quick), quick ? 0.5 : 16.0));
    if (extremes && !rods) extremeRows.push_back(extremeChute(benchBed(3.0, quick ? 3.0 : 40.0, quick), quick ? 0.5 : 16.0));
    std::sort(extremeRows.begin(), extremeRows.end(),
              [](const DemExtremeRow& a, const DemExtremeRow& b) { return a.ar < b.ar || (a.ar == b.ar && a.H < b.H); });
    std::cout << (quick ? "\nextreme cases, quick size (spheres at H = 2 d, a small box of AR 3 rods; 0.5 tau)"
                        : "\nextreme cases at full size (spheres at H = 2 d and 40 d, AR 3 rods at H = 40 d; 16 tau)")
              << ": a settled bed, then the 60 deg acceleration phase with the paper's parameters "
                 "(a lost particle, a NaN or an overlap beyond 5 % of d would stop the bench with an error); wall time "
                 "includes the settling\n"
              << std::setw(6) << "AR" << std::setw(8) << "H (d)" << std::setw(10) << "atoms" << std::setw(10) << "tau" << std::setw(14)
              << "max overlap" << std::setw(18) << "max KE/n (mgd)" << std::setw(18) << "final KE/n" << "wall s\n";
    for (const auto& r : extremeRows)
      std::cout << std::setw(6) << r.ar << std::setw(8) << r.H << std::setw(10) << r.atoms << std::setw(10) << r.tau << std::setw(14)
                << r.maxOverlap << std::setw(18) << r.maxKePerParticle << std::setw(18) << r.finalKePerParticle << r.wall << "\n";
  }
  app::OutputStage stage(out);
  app::CsvWriter csv({"AR", "H", "threads", "bodies", "atoms", "atom_steps_per_s", "best_atom_steps_per_s", "wall_s_per_tau", "u",
                      "steps_per_list_build", "steps_per_near_build", "lammps_atom_steps_per_s", "lammps_best_atom_steps_per_s", "ratio_to_lammps"});
  record.write(csv);
  if (!stateNote.empty()) csv.comment(stateNote);
  csv.comment("atoms: every sphere, base and rods' sub-spheres included; bodies: flowing spheres or rods; steps_per_list_build: "
              "timed steps per Verlet list build over the row's repeats (inf: none); steps_per_near_build: timed steps per build of one "
              "part's near list (one part per thread; inf: none or near lists off)");
  csv.comment("lammps_*: LAMMPS (gran/hooke/history; rods rigid/small) on the same state and as many MPI ranks as the row's threads, "
              "each run right after that row's repeat (--lammps; 0: not run, e.g. 2 ranks without mpirun); ratio_to_lammps: median over the repeats of ours / the LAMMPS run after it; decks in lammps_*.in and lammps_*.data");
  for (const auto& r : rows)
    csv.row({r.ar, r.H, static_cast<double>(r.threads), static_cast<double>(r.bodies), static_cast<double>(r.atoms), r.rate, r.bestRate,
             r.wallPerTau, r.u, r.stepsPerListBuild, r.stepsPerNearBuild, r.lammpsRate, r.lammpsBest, r.pairedRatio});
  if (!rows.empty()) stage.writeText("bench_dem.csv", csv.str());
  for (const auto& [name, deck] : decks) {
    stage.writeText(name + ".in", deck.input);
    stage.writeText(name + ".data", deck.data);
  }
  app::CsvWriter ext({"AR", "H", "atoms", "tau", "max_overlap", "max_ke_per_particle", "final_ke_per_particle", "wall_s"});
  record.write(ext);
  for (const auto& r : extremeRows)
    ext.row({r.ar, r.H, static_cast<double>(r.atoms), r.tau, r.maxOverlap, r.maxKePerParticle, r.finalKePerParticle, r.wall});
  if (!extremeRows.empty()) stage.writeText("bench_dem_extremes.csv", ext.str());
  for (const auto& p : stage.commit()) std::cout << "wrote " << p.string() << "\n";
  return 0;
}

}  // namespace

void addBenchDem(CLI::App& bench, Runner& run) {
  auto* cmd = bench.add_subcommand("dem", "throughput of the DEM engine on the paper's chute (spheres, AR 3 rods), extreme cases");
  auto out = std::make_shared<std::string>("out/bench_dem");
  auto quick = std::make_shared<bool>(false);
  auto part = std::make_shared<std::string>("all");
  cmd->add_option("--out", *out, "output directory");
  cmd->add_option("--part", *part, "what to run: all, spheres (H = 20 d and 40 d), rods (AR 3, H = 40 d, with its extreme case) or extremes")
      ->check(CLI::IsMember({"all", "spheres", "rods", "extremes"}));
  auto lammps = std::make_shared<bool>(false);
  auto maxThreads = std::make_shared<int>(2);
  cmd->add_option("--threads", *maxThreads, "throughput rows for 1 .. this many OpenMP threads")->check(CLI::Range(1, 64));
  cmd->add_flag("--quick", *quick, "a few seconds' version (spheres at H = 4 d, a small box of rods)");
  cmd->add_flag("--lammps", *lammps,
                "also run LAMMPS (`lmp` on PATH) on the same state for the same steps after each repeat, on as many MPI ranks as "
                "the repeat's threads (`mpirun` for more than one); "
                "writes its decks");
  auto from = std::make_shared<std::string>();
  auto* fromOpt = cmd->add_option("--from", *from,
                                  "time the state of a checkpoint instead (any granflow dem, steady or hstop checkpoint file, or a "
                                  "checkpoints directory: its newest), continued with its run's contact law, dt and gravity");
  fromOpt->excludes(cmd->get_option("--part"));
  fromOpt->excludes(cmd->get_option("--quick"));
  cmd->callback([&run, out, quick, part, lammps, maxThreads, from] {
    run = [out, quick, part, lammps, maxThreads, from] { return runBenchDem(*out, *quick, *part, *lammps, *maxThreads, *from); };
  });
}

}  // namespace granflow::cli
