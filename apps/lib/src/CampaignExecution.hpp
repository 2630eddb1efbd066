#pragma once
// Running the runs of a campaign plan (internal to Campaign.cpp): on local worker threads and,
// when the campaign runs under mpirun, on every other rank. Rank 0 schedules: a run goes to the
// first free slot once its warm-start parent has finished, in plan order; the other ranks run
// what it sends. Every run writes its own directory (a shared file system), so which rank ran
// it changes nothing in its results.
#include <algorithm>
#include <atomic>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "granflow/app/Campaign.hpp"

namespace granflow::app::detail {

/// The cores of one process's campaign workers (jobs x threads_per_run). A worker with no run to
/// start (the campaign's tail, or a chain waiting for its parent) lends its cores to the runs
/// under way, which take them at their next progress sample and give them back when it starts
/// one: results do not depend on the thread count (tests/test_dem_contact.cpp), each run's CPU
/// cost is integrated over its thread counts (RunRecord::threadSeconds).
class CoreShare {
 public:
  /// Lent cores stop at this many threads per run (a user's larger threads_per_run stands): the
  /// engine's slabs of spheres serve 2-8 threads in a chute of 20-40 d (README > Speed).
  static constexpr int kMaxLentThreads = 8;
  CoreShare(int workers, int threadsPerRun) : workers_(std::max(1, workers)), threadsPerRun_(std::max(1, threadsPerRun)) {}
  /// A run has started or ended on a worker.
  void started() { busy_.fetch_add(1); }
  void ended() { busy_.fetch_sub(1); }
  /// Threads for one run now: the workers' cores shared by the runs under way.
  int threadsPerRun() const {
    const int runs = std::max(1, busy_.load());
    return std::max(threadsPerRun_, std::min(kMaxLentThreads, threadsPerRun_ * workers_ / runs));
  }

 private:
  const int workers_, threadsPerRun_;
  std::atomic<int> busy_{0};
};

/// Runs one run of the plan in its directory to its outcome.toml (a failure is an outcome), on
/// plan.threadsPerRun threads, or on what `cores` gives it.
RunOutcome executeRun(const CampaignPlan& plan, const CampaignRun& run, const CampaignOptions& options, CoreShare* cores = nullptr);

/// Runs `pending` (plan order) on options.jobs local workers and, when options.world is
/// distributed, options.jobs more on each other rank; `finished` names the runs that already
/// have an outcome. A line per start and finish on `out`. Rank 0 only.
void executeRuns(const CampaignPlan& plan, const std::vector<const CampaignRun*>& pending, const std::map<std::string, bool>& finished,
                 const CampaignOptions& options, std::ostream& out);

/// Rank 0, distributed: waits until every other rank has read the plan (InputError if one
/// could not), so that nothing is written for a campaign a rank cannot run.
void awaitRanks(const MpiWorld& world);

/// Rank 0, distributed: tells every other rank that there is nothing (more) to run.
void releaseRanks(const MpiWorld& world);

/// The other ranks: report ready, then run what rank 0 sends on options.jobs workers until it
/// says stop.
void serveRuns(const CampaignPlan& plan, const CampaignOptions& options);

/// A rank other than 0 that could not read the campaign tells rank 0 (which then stops them all).
void reportPlanFailure(const MpiWorld& world);

}  // namespace granflow::app::detail
