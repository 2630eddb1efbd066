#pragma once
// Running a campaign plan (CampaignPlan.hpp) and reading where one stands, from its files alone.
//
//   <dir>/campaign.toml        the resolved campaign scene (a later `run` must match it)
//   <dir>/plan.csv             every run with its parameters, particles and estimated cost
//   <dir>/campaign.lock        flock'ed by the process running the campaign (a killed one releases it)
//   <dir>/runs/<id>/           one run: scene.toml, log.txt, its steady/hstop outputs, checkpoints/,
//                              final/ (a steady run's final state while a warm-start child needs it)
//                              and outcome.toml once it has finished (done or failed, with the reason)
//   <dir>/steady.csv, hstop.csv, calibration.h5 (+ the fit's other files and figures)
//
// A run's result depends only on its scene (and its threads and build), never on the schedule:
// workers (threads of this process, and under mpirun those of every rank) take runs in plan
// order as their warm-start parents finish. Killed at any moment, the
// same command continues: finished runs are kept, unfinished ones resume from their checkpoints.
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "granflow/app/CampaignPlan.hpp"

namespace granflow::app {

/// What outcome.toml says of a finished run.
struct RunOutcome {
  std::string status;   ///< "done" or "failed"
  std::string result;   ///< steady: steady, stopped, not_steady; hstop: bracketed; failed: error
  std::string reason;   ///< why it failed, or "" when done
  double wallSeconds = 0.0;    ///< all processes of the run
  double threadSeconds = 0.0;  ///< wall time x threads, process by process (threads may change on resume)
  double steps = 0.0;          ///< engine steps
  int threads = 1;             ///< threads_per_run of the process that finished it (lent cores aside: threadSeconds counts them)
  double sphereSteps() const;
  double spheres = 0.0;
  double cpuHours() const { return threadSeconds / 3600.0; }
};

std::optional<RunOutcome> readOutcome(const std::filesystem::path& runDir);

class MpiWorld;

struct CampaignOptions {
  int jobs = 1;                       ///< workers per process (per MPI rank)
  std::vector<std::filesystem::path> imports;  ///< directories of an earlier campaign whose finished runs to take
  bool extend = false;                ///< not-steady runs continue from their checkpoints (a larger max_tau)
  const MpiWorld* world = nullptr;    ///< the MPI job (rank 0 schedules, the others run); nullptr: this process alone
};

/// `granflow campaign run`: joins the MPI job when started by mpirun (MpiWorld), plans on every
/// rank, then runCampaign. Rank 0 writes the campaign's tables; every rank runs runs.
int runCampaignCommand(const std::filesystem::path& scene, const std::vector<std::string>& overrides, CampaignOptions options,
                       std::ostream& out, std::ostream& err);

/// Runs every run without an outcome, then collects the tables and fits. Returns the exit code
/// (0: every run finished and, if asked, the fit written). Throws InputError for bad input,
/// a changed scene or a campaign already running in the directory.
int runCampaign(const CampaignPlan& plan, const CampaignOptions& options, std::ostream& out, std::ostream& err);

/// `granflow campaign plan`: every run with its particles and estimated cost.
void printPlan(const CampaignPlan& plan, int jobs, std::ostream& out);

/// `granflow campaign status DIR`: done / running / pending / failed with reasons, CPU-hours and an ETA.
void printStatus(const std::filesystem::path& dir, std::ostream& out);

/// The cost model's rates (sphere-steps per second of one thread) for spheres and for rods, each
/// the scene's, else that of the campaign's finished runs of its kind, else referenceRate(),
/// with where it came from. Read once per report: it reads every run's outcome.
struct PlanRates {
  double spheres = 0.0, rods = 0.0;
  std::string spheresSource, rodsSource;
  double of(bool rodRun) const { return rodRun ? rods : spheres; }
};
PlanRates planRates(const CampaignPlan& plan);

}  // namespace granflow::app
