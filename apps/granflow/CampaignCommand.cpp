// granflow campaign: one command from a grid of h_stop and steady runs (paper Table 1) to a
// calibration. `plan` lists every run with its cost, `run` runs them (resumably, on --jobs local
// workers) and fits, `status` says where a campaign directory stands. The work is in
// app::planCampaign and app::runCampaign (CampaignPlan.hpp, Campaign.hpp).
#include <iostream>

#include "Commands.hpp"
#include "granflow/app/Campaign.hpp"

namespace granflow::cli {
namespace {

struct CampaignOptions : SceneOptions {
  app::CampaignOptions run;
  std::vector<std::string> imports;
  std::string dir;
};

}  // namespace

void addCampaignCommand(CLI::App& app, Runner& run) {
  auto* cmd = app.add_subcommand("campaign", "a DEM campaign: h_stop and steady runs per AR (sections [chute] [contact] [hstop] "
                                             "[steady] [observables] [campaign] [[campaign.ar]] [output]) to a calibration");
  cmd->require_subcommand(1);
  auto o = std::make_shared<CampaignOptions>();
  auto* runCmd = cmd->add_subcommand("run", "run every unfinished run (resuming interrupted ones), collect steady.csv and "
                                            "hstop.csv, fit calibration.h5; the same command continues a killed campaign");
  o->add(*runCmd);
  runCmd->add_option("--jobs", o->run.jobs, "workers of this process (of each MPI rank under mpirun), each running one run with [campaign] "
                                          "threads_per_run threads")
      ->check(CLI::Range(1, 1024));
  runCmd->add_option("--import", o->imports,
                     "take finished runs (their small result files, never checkpoints) of the same scene from another campaign "
                     "directory, e.g. a committed docs/validation/... (repeatable)")
      ->check(CLI::ExistingDirectory);
  runCmd->add_flag("--extend", o->run.extend,
                   "continue the runs that were not steady by max_tau from their checkpoints: give the same scene with a longer "
                   "--set steady.max_tau=...; their warm-start children start again from the new final states");
  runCmd->callback([&run, o] {
    run = [o] {
      app::CampaignOptions opts = o->run;
      for (const auto& d : o->imports) opts.imports.emplace_back(d);
      return app::runCampaignCommand(o->scene, o->overrides, opts, std::cout, std::cerr);
    };
  });
  auto* planCmd = cmd->add_subcommand("plan", "list every run with its particles and estimated cost (CPU-hours; wall time "
                                              "for --jobs workers); nothing is run or written");
  o->add(*planCmd);
  planCmd->add_option("--jobs", o->run.jobs, "workers the wall time is estimated for")->check(CLI::Range(1, 100000));
  planCmd->callback([&run, o] {
    run = [o] {
      app::printPlan(app::planCampaign(o->scene, o->overrides), o->run.jobs, std::cout);
      return 0;
    };
  });
  auto* statusCmd = cmd->add_subcommand("status", "done / running / pending / failed runs of a campaign directory, with "
                                                  "reasons, CPU-hours spent and what is left (read from its files alone)");
  statusCmd->add_option("dir", o->dir, "the campaign's [output] dir")->required()->check(CLI::ExistingDirectory);
  statusCmd->callback([&run, o] {
    run = [o] {
      app::printStatus(o->dir, std::cout);
      return 0;
    };
  });
}

}  // namespace granflow::cli
