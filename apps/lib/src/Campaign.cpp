#include "granflow/app/Campaign.hpp"

#include "CampaignExecution.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <condition_variable>
#include <fstream>
#include <iomanip>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <toml++/toml.h>

#include "granflow/app/CalibrationIO.hpp"
#include "granflow/app/CommandLog.hpp"
#include "granflow/app/ContractTables.hpp"
#include "granflow/app/CsvTable.hpp"
#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/FidelityPresets.hpp"
#include "granflow/app/Figures.hpp"
#include "granflow/app/FitReport.hpp"
#include "granflow/app/HstopRun.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/Interrupt.hpp"
#include "granflow/app/MpiWorld.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/SteadyRun.hpp"
#include "granflow/app/Version.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace granflow::app {
namespace {

namespace fs = std::filesystem;

const char* kindName(RunKind k) { return k == RunKind::Hstop ? "hstop" : "steady"; }

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The campaign's lock: flock on <dir>/campaign.lock, released by the kernel when the process dies.
class CampaignLock {
 public:
  CampaignLock(const fs::path& dir, int jobs, int threads) {
    const fs::path file = dir / "campaign.lock";
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(file.string() + ": cannot open the campaign lock");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError(dir.string() + ": another granflow campaign process is running in this directory (" + readText(file) +
                       "); wait for it, or stop it and run again");
    }
    const std::string text = "pid " + std::to_string(::getpid()) + ", " + std::to_string(jobs) + " jobs of " + std::to_string(threads) +
                             " threads, since " + utcTimestamp();
    if (::ftruncate(fd_, 0) != 0 || ::write(fd_, text.data(), text.size()) < 0) { /* the lock holds; the note is optional */ }
  }
  ~CampaignLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  CampaignLock(const CampaignLock&) = delete;
  CampaignLock& operator=(const CampaignLock&) = delete;

 private:
  int fd_ = -1;
};

/// Is a campaign process running in dir (its lock held)? Its note, if so.
std::optional<std::string> campaignRunning(const fs::path& dir) {
  const fs::path file = dir / "campaign.lock";
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  const bool held = ::flock(fd, LOCK_SH | LOCK_NB) != 0;
  ::close(fd);
  if (!held) return std::nullopt;
  return readText(file);
}

// CPU-hours (thread-hours) of `steps` of the run (its expected or its longest) at a rate per
// thread; its wall time on threads_per_run threads is that over the threads.
double cpuHours(const CampaignRun& r, double steps, const PlanRates& rates) {
  return steps * static_cast<double>(r.spheres) / rates.of(r.rods) / 3600.0;
}

const char* const kPlanColumns = "id,kind,AR,theta_deg,H,seed,parent,particles,spheres,dt_tau,estimated_steps,maximum_steps,estimated_cpu_hours";

std::string planCsv(const CampaignPlan& plan) {
  const PlanRates rates = planRates(plan);
  std::ostringstream csv;
  csv << "# granflow campaign plan of " << plan.sceneFile.string() << " (granflow " << codeVersion() << ", " << utcTimestamp() << "); "
      << plan.threadsPerRun << " threads per run\n"
      << "# theta_deg: steady runs only (deg); H: target settled thickness (d); parent: the run whose final state it starts from; "
         "particles: spheres or rods; spheres: moving spheres; dt in tau; cost at the plan's rate (granflow campaign plan)\n"
      << kPlanColumns << "\n";
  for (const auto& r : plan.runs)
    csv << std::setprecision(10) << r.id << "," << kindName(r.kind) << "," << r.ar << "," << (r.kind == RunKind::Steady ? r.thetaDeg : 0.0)
        << "," << r.H << "," << r.seed << "," << r.parent << "," << r.particles << "," << r.spheres << "," << r.dt << ","
        << r.estimatedSteps << "," << r.maximumSteps << "," << cpuHours(r, r.estimatedSteps, rates) << "\n";
  return csv.str();
}

// plan.csv as rows of named text cells.
std::vector<std::map<std::string, std::string>> readPlanCsv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (!l.empty() && l.back() == ',') cells.emplace_back();
    return cells;
  };
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) {
      if (line != kPlanColumns) throw InputError(file.string() + ":" + std::to_string(lineNo) + ": not a granflow campaign plan header");
      header = split(line);
      continue;
    }
    const auto cells = split(line);
    if (cells.size() != header.size())
      throw InputError(file.string() + ":" + std::to_string(lineNo) + ": " + std::to_string(cells.size()) + " cells, the header has " +
                       std::to_string(header.size()));
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < cells.size(); ++k) row[header[k]] = cells[k];
    rows.push_back(std::move(row));
  }
  return rows;
}

// Copies a finished run of an earlier campaign (outcome, scene, results; never checkpoints).
bool importRun(const fs::path& from, const fs::path& to, const Scene& scene) {
  if (!readOutcome(from) || !fs::exists(from / "scene.toml")) return false;
  // The same run: its scene but for the directory it was made in.
  if (resolvedWithout(readText(from / "scene.toml"), "output", "dir") != resolvedWithout(scene.resolvedToml(), "output", "dir"))
    return false;
  fs::create_directories(to);
  // A final state an unfinished warm-start child still needs comes along (never checkpoints).
  if (fs::is_directory(from / "final")) fs::copy(from / "final", to / "final", fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  for (const auto& e : fs::directory_iterator(from)) {
    if (!e.is_regular_file()) continue;  // checkpoints/
    const std::string name = e.path().filename().string();
    if (name == "outcome.toml" || name == "scene.toml" || name == "running") continue;
    fs::copy_file(e.path(), to / name, fs::copy_options::overwrite_existing);
  }
  writeFileAtomic(to / "scene.toml", scene.resolvedToml());
  fs::copy_file(from / "outcome.toml", to / "outcome.toml", fs::copy_options::overwrite_existing);  // last: the run is finished
  return true;
}

std::string formatHours(double h) {
  std::ostringstream s;
  if (h < 1.0 / 60.0) s << std::setprecision(3) << h * 3600.0 << " s";
  else if (h < 1.0) s << std::setprecision(3) << h * 60.0 << " min";
  else s << std::setprecision(3) << h << " h";
  return s.str();
}

// Greedy list schedule of the runs' estimated wall times onto `jobs` workers, parents first.
double scheduledWallHours(const std::vector<const CampaignRun*>& runs, const PlanRates& rates, int jobs, int threadsPerRun) {
  std::vector<double> workers(static_cast<std::size_t>(std::max(1, jobs)), 0.0);
  std::map<std::string, double> end;
  for (const CampaignRun* r : runs) {
    auto w = std::min_element(workers.begin(), workers.end());
    const double start = std::max(*w, r->parent.empty() || !end.count(r->parent) ? 0.0 : end[r->parent]);
    *w = start + cpuHours(*r, r->estimatedSteps, rates) / threadsPerRun;
    end[r->id] = *w;
  }
  return *std::max_element(workers.begin(), workers.end());
}

void collectAndFit(const CampaignPlan& plan, std::ostream& out, std::ostream& err) {
  std::vector<flowrule::SteadyPoint> steady;
  std::vector<flowrule::HstopPoint> hstop;
  for (const auto& r : plan.runs) {
    const auto o = readOutcome(runDir(plan, r));
    if (!o || o->status != "done") continue;
    if (r.kind == RunKind::Steady) {
      const auto t = readSteadyTable(runDir(plan, r) / "steady.csv");
      steady.insert(steady.end(), t.points.begin(), t.points.end());
    } else {
      const auto t = readHstopTable(runDir(plan, r) / "hstop.csv");
      hstop.insert(hstop.end(), t.points.begin(), t.points.end());
    }
  }
  const std::string origin = "granflow campaign of " + plan.sceneFile.string();
  const RunRecord record("granflow campaign run " + plan.sceneFile.string(), plan.resolvedToml);
  {
    OutputStage stage(plan.dir);
    stage.writeText("steady.csv", steadyTableCsv(steady, origin + ": the steady runs' rows, in plan order", &record));
    stage.writeText("hstop.csv", hstopTableCsv(hstop, origin + ": the h_stop runs' rows, in plan order", &record));
    stage.commit();
  }
  out << "tables: " << steady.size() << " steady-flow rows in " << (plan.dir / "steady.csv").string() << ", " << hstop.size()
      << " h_stop rows in " << (plan.dir / "hstop.csv").string() << "\n";
  if (!plan.fit) return;
  FitRequest req;
  req.gamma = plan.fitGamma;
  req.figures = plan.figures;
  req.origin = origin;
  fitAndWrite(readSteadyTable(plan.dir / "steady.csv"), readHstopTable(plan.dir / "hstop.csv"), plan.dir, req, record, out, err);
  // The paper's Table 2 beside the campaign's fit (figures in the style of its Figs. 2 and 3).
  writeFileAtomic(plan.dir / "table2_reference.csv",
                  calibrationCsv(flowrule::embeddedCalibration(), "the paper's Table 2 (granflow's embedded calibration), for comparison"));
  if (plan.figures && drawFigure("campaign_figures.py", {plan.dir.string()}, err))
    out << "figures: " << (plan.dir / "campaign_fig3.png").string() << " and campaign_fig2_ar<AR>.png (paper Figs. 2 and 3, Table 2 dashed)\n";
}

}  // namespace

double RunOutcome::sphereSteps() const { return steps * spheres; }

std::optional<RunOutcome> readOutcome(const fs::path& dir) {
  const fs::path file = dir / "outcome.toml";
  if (!fs::is_regular_file(file)) return std::nullopt;
  try {
    const toml::table t = toml::parse_file(file.string());
    RunOutcome o;
    o.status = t["status"].value_or(std::string());
    o.result = t["result"].value_or(std::string());
    o.reason = t["reason"].value_or(std::string());
    o.wallSeconds = t["wall_s"].value_or(0.0);
    o.steps = t["steps"].value_or(0.0);
    o.spheres = t["spheres"].value_or(0.0);
    o.threads = static_cast<int>(t["threads"].value_or(1LL));
    // Outcomes written before thread_s was recorded: their runs kept one thread count.
    o.threadSeconds = t["thread_s"].value_or(o.wallSeconds * o.threads);
    if (o.status != "done" && o.status != "failed") return std::nullopt;
    return o;
  } catch (const toml::parse_error&) {
    return std::nullopt;  // a damaged outcome: the run is not finished
  }
}

PlanRates planRates(const CampaignPlan& plan) {
  PlanRates rates;
  // Measured: sphere-steps over thread-seconds of the finished runs of each kind.
  double sphereSteps[2] = {0.0, 0.0}, threadSeconds[2] = {0.0, 0.0};
  int finished[2] = {0, 0};
  if (!plan.rate)
    for (const auto& r : plan.runs) {
      const auto o = readOutcome(runDir(plan, r));
      if (!o || o->wallSeconds <= 0.0 || o->steps <= 0.0) continue;
      sphereSteps[r.rods] += o->sphereSteps();
      threadSeconds[r.rods] += o->threadSeconds;
      ++finished[r.rods];
    }
  for (const bool rods : {false, true}) {
    double& rate = rods ? rates.rods : rates.spheres;
    std::string& source = rods ? rates.rodsSource : rates.spheresSource;
    if (plan.rate) {
      rate = *plan.rate;
      source = "[campaign] rate_sphere_steps_per_s";
    } else if (finished[rods] > 0 && threadSeconds[rods] > 0.0) {
      rate = sphereSteps[rods] / threadSeconds[rods];
      source = "measured over " + std::to_string(finished[rods]) + " finished runs of this campaign";
    } else {
      rate = referenceRate(rods, plan.preset);
      source = "granflow's reference rate for the " + plan.preset + " preset, README > Campaigns";
    }
  }
  return rates;
}

void printPlan(const CampaignPlan& plan, int jobs, std::ostream& out) {
  const PlanRates rates = planRates(plan);
  out << "campaign " << plan.sceneFile.string() << ": " << plan.runs.size() << " runs into " << plan.dir.string() << ", "
      << plan.threadsPerRun << " threads per run" << (plan.warmStart ? ", warm-start chains in descending theta" : "") << "\n";
  out << std::left << std::setw(44) << "run" << std::setw(10) << "particles" << std::setw(9) << "spheres" << std::setw(12)
      << "est. steps" << std::setw(12) << "CPU-h" << "warm start from\n";
  double cpu = 0.0, cpuMax = 0.0;
  std::vector<const CampaignRun*> all;
  for (const auto& r : plan.runs) {
    const double h = cpuHours(r, r.estimatedSteps, rates);
    cpu += h;
    cpuMax += cpuHours(r, r.maximumSteps, rates);
    out << std::left << std::setw(44) << r.id << std::setw(10) << r.particles << std::setw(9) << r.spheres << std::setw(12)
        << std::setprecision(3) << r.estimatedSteps << std::setw(12) << h << (r.parent.empty() ? "-" : r.parent) << "\n";
    all.push_back(&r);
  }
  out << std::setprecision(3) << "estimated cost: " << cpu << " CPU-hours (at most " << cpuMax << " if every run takes its longest protocol)"
      << "; wall time with " << jobs << " job" << (jobs > 1 ? "s" : "") << " of " << plan.threadsPerRun << " thread"
      << (plan.threadsPerRun > 1 ? "s" : "") << ": " << formatHours(scheduledWallHours(all, rates, jobs, plan.threadsPerRun)) << "\n"
      << "rates: spheres " << rates.spheres << " sphere-steps/s per thread (" << rates.spheresSource << "), rods " << rates.rods << " ("
      << rates.rodsSource << ")\n";
}

namespace {

// Tells the other ranks to stop, once: when the runs are done, or on the way out of an error.
struct ReleaseRanks {
  const MpiWorld* world = nullptr;
  void release() {
    if (world && world->distributed()) detail::releaseRanks(*world);
    world = nullptr;
  }
  ~ReleaseRanks() { release(); }
};

}  // namespace

int runCampaignCommand(const fs::path& scene, const std::vector<std::string>& overrides, CampaignOptions options, std::ostream& out,
                       std::ostream& err) {
  const MpiWorld world;
  options.world = &world;
  std::optional<CampaignPlan> plan;
  try {
    plan = planCampaign(scene, overrides);
  } catch (...) {
    detail::reportPlanFailure(world);
    throw;
  }
  return runCampaign(*plan, options, out, err);
}

int runCampaign(const CampaignPlan& plan, const CampaignOptions& options, std::ostream& terminalOut, std::ostream& terminalErr) {
  const MpiWorld* world = options.world;
  if (world && world->rank() > 0) {
    detail::serveRuns(plan, options);
    return 0;
  }
  // Rank 0 of a distributed campaign: every other rank has read the plan, and is told to stop
  // however this ends (an error here, before any run, included).
  if (world && world->distributed()) detail::awaitRanks(*world);
  ReleaseRanks stopRanks{world};
  const int workers = options.jobs * (world ? world->size() : 1);
  fs::create_directories(plan.dir);
  const CampaignLock lock(plan.dir, workers, plan.threadsPerRun);
  // The campaign's own log, <dir>/log.txt: this report (each run's progress is in its own log).
  CommandLog log(terminalOut, terminalErr);
  std::ostream& out = log.out();
  std::ostream& err = log.err();
  const fs::path recorded = plan.dir / "campaign.toml";
  // The threads of each run are the scheduler's to choose: results do not depend on them
  // (bit for bit, tests/test_dem_contact.cpp), so a campaign resumes on other threads_per_run
  // (a batch job given more cores per task) and each run's CPU cost counts every process at its own.
  const std::string before = fs::exists(recorded) ? resolvedWithout(readText(recorded), "campaign", "threads_per_run") : std::string();
  const std::string now = resolvedWithout(plan.resolvedToml, "campaign", "threads_per_run");
  const bool longer = fs::exists(recorded) && differsOnlyByLongerMaxTau(before, now);
  if (fs::exists(recorded) && before != now && !(options.extend && longer))
    throw InputError(recorded.string() + ": this directory holds a campaign of another scene (or other --set values); "
                     "run it with the scene that started it, or choose another [output] dir" +
                     (longer ? std::string(" (to continue the runs that were not steady with this longer max_tau, add --extend)") : ""));
  if (options.extend) {
    // Runs that were not steady by max_tau go on from their checkpoints; the warm-start
    // children of an extended run start again from its new final state.
    std::size_t extended = 0, reset = 0;
    std::vector<std::string> redo;
    for (const auto& r : plan.runs) {
      const auto o = readOutcome(runDir(plan, r));
      if (o && o->result == "not_steady" && !checkpointsNewestFirst(runDir(plan, r) / "checkpoints").empty()) {
        fs::remove(runDir(plan, r) / "outcome.toml");
        redo.push_back(r.id);
        ++extended;
      }
    }
    for (const auto& r : plan.runs)  // plan order: a parent comes before its children
      if (!r.parent.empty() && std::find(redo.begin(), redo.end(), r.parent) != redo.end() &&
          std::find(redo.begin(), redo.end(), r.id) == redo.end()) {
        std::error_code ec;
        fs::remove_all(runDir(plan, r), ec);
        redo.push_back(r.id);
        ++reset;
      }
    out << "--extend: " << extended << " run(s) that were not steady continue, " << reset << " warm-start child run(s) start again\n";
  }
  std::string command = "granflow campaign run " + plan.sceneFile.string();
  for (const auto& o : plan.overrides) command += " --set '" + o + "'";
  log.open(plan.dir, command, plan.resolvedToml, false);
  writeFileAtomic(recorded, plan.resolvedToml);
  writeFileAtomic(plan.dir / "plan.csv", planCsv(plan));

  std::size_t imported = 0;
  for (const auto& from : options.imports) {
    if (!fs::is_directory(from / "runs")) throw InputError("--import " + from.string() + ": not a campaign directory (no runs/)");
    for (const auto& r : plan.runs)
      if (!readOutcome(runDir(plan, r)) && importRun(from / "runs" / r.id, runDir(plan, r), runScene(plan, r))) ++imported;
  }
  if (!options.imports.empty()) out << "imported " << imported << " finished runs\n";

  std::map<std::string, bool> finished;
  std::vector<const CampaignRun*> pending;
  for (const auto& r : plan.runs) {
    if (readOutcome(runDir(plan, r))) finished[r.id] = true;
    else pending.push_back(&r);
  }
  out << "campaign " << plan.sceneFile.string() << ": " << plan.runs.size() << " runs, " << plan.runs.size() - pending.size()
      << " finished, " << pending.size() << " to run on " << workers << " job(s) of " << plan.threadsPerRun << " thread(s)";
  if (world && world->distributed()) out << " (" << world->size() << " MPI ranks of " << options.jobs << " job(s) each)";
  out << "\n" << std::flush;
  const auto start = std::chrono::steady_clock::now();
  detail::executeRuns(plan, pending, finished, options, out);
  stopRanks.release();
  if (interruptSignal()) {
    std::size_t left = 0;
    for (const auto& r : plan.runs) left += readOutcome(runDir(plan, r)) ? 0 : 1;
    throwIfInterrupted("the campaign stopped with " + std::to_string(plan.runs.size() - left) + " of " + std::to_string(plan.runs.size()) +
                       " runs finished; the runs under way wrote checkpoints. Run the same command to continue (tables and fit "
                       "are written when every run has finished)");
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  int failed = 0;
  double cpu = 0.0;
  for (const auto& r : plan.runs) {
    const auto o = readOutcome(runDir(plan, r));
    if (!o) continue;
    cpu += o->cpuHours();
    if (o->status == "failed") {
      ++failed;
      err << "warning: run " << r.id << " failed: " << o->reason << "\n";
    }
  }
  out << std::setprecision(4) << "runs finished: " << plan.runs.size() - static_cast<std::size_t>(failed) << " done, " << failed
      << " failed; this process " << wall << " s, all runs " << formatHours(cpu) << " of CPU time\n";
  collectAndFit(plan, out, err);
  return 0;
}

void printStatus(const fs::path& dir, std::ostream& out) {
  const fs::path planFile = dir / "plan.csv";
  if (!fs::is_regular_file(planFile))
    throw InputError(dir.string() + ": not a campaign directory (no plan.csv; `granflow campaign run SCENE` writes it)");
  const auto plan = readPlanCsv(planFile);
  const auto running = campaignRunning(dir);
  std::map<std::string, int> count;
  double spent = 0.0, estimatedDone = 0.0, remaining = 0.0;
  std::vector<std::string> lines;
  for (const auto& row : plan) {
    const std::string& id = row.at("id");
    const fs::path rd = dir / "runs" / id;
    double est = 0.0;
    try {
      est = std::stod(row.at("estimated_cpu_hours"));
    } catch (const std::exception&) {
      throw InputError(planFile.string() + ": run " + id + ": estimated_cpu_hours is not a number");
    }
    std::string state;
    if (const auto o = readOutcome(rd)) {
      state = o->status;
      spent += o->cpuHours();
      estimatedDone += est;
      if (o->status == "failed") lines.push_back("  failed  " + id + ": " + o->reason);
    } else {
      remaining += est;
      const bool started = !checkpointsNewestFirst(rd / "checkpoints").empty();
      if (fs::exists(rd / "running") && running) {
        state = "running";
        lines.push_back("  running " + id + (started ? " (checkpointed)" : ""));
      } else {
        state = started ? "interrupted" : "pending";
        if (started) lines.push_back("  interrupted " + id + " (resumes from its checkpoints)");
      }
    }
    ++count[state];
  }
  out << "campaign " << dir.string() << ": " << plan.size() << " runs: " << count["done"] << " done, " << count["running"]
      << " running, " << count["interrupted"] << " interrupted, " << count["pending"] << " pending, " << count["failed"] << " failed\n";
  out << (running ? "a campaign process is running: " + *running : std::string("no campaign process is running")) << "\n";
  for (const auto& l : lines) out << l << "\n";
  out << std::setprecision(3) << "CPU time of the finished runs: " << formatHours(spent);
  if (estimatedDone > 0.0) out << " (the plan estimated " << formatHours(estimatedDone) << ")";
  out << "\n";
  if (remaining > 0.0) {
    const double scale = estimatedDone > 0.0 && spent > 0.0 ? spent / estimatedDone : 1.0;
    out << "left: " << formatHours(remaining * scale) << " of CPU time"
        << (estimatedDone > 0.0 ? " (the plan's estimate scaled by what the finished runs cost)" : " (the plan's estimate)");
    // The running process's jobs and threads (its lock note: "pid P, J jobs of T threads, since
    // ..."; "J jobs, since" before granflow recorded the threads): an ETA.
    int jobs = 0, threads = 1;
    if (running) {
      const auto comma = running->find(", ");
      if (comma != std::string::npos) jobs = std::atoi(running->c_str() + comma + 2);
      const auto of = running->find(" jobs of ");
      if (of != std::string::npos) threads = std::max(1, std::atoi(running->c_str() + of + 9));
    }
    if (jobs > 0)
      out << "; ETA about " << formatHours(remaining * scale / (jobs * threads)) << " at its " << jobs << " job(s) of " << threads
          << " thread(s)";
    out << "\n";
  }
}

}  // namespace granflow::app
