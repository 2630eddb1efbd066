#pragma once
// Running the runs of a campaign plan (internal to Campaign.cpp): on local worker threads and,
// when the campaign runs under mpirun, on every other rank. Rank 0 schedules: a run goes to the
// first free slot once its warm-start parent has finished, in plan order; the other ranks run
// what it sends. Every run writes its own directory (a shared file system), so which rank ran
// it changes nothing in its results.
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "granflow/app/Campaign.hpp"

namespace granflow::app::detail {

/// Runs one run of the plan in its directory to its outcome.toml (a failure is an outcome).
RunOutcome executeRun(const CampaignPlan& plan, const CampaignRun& run, const CampaignOptions& options);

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
