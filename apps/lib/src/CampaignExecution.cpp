#include "CampaignExecution.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <iomanip>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>
#include <toml++/toml.h>

#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/app/HstopRun.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/Interrupt.hpp"
#include "granflow/app/MpiWorld.hpp"
#include "granflow/app/OutputStage.hpp"
#include "granflow/app/Progress.hpp"
#include "granflow/app/RunRecord.hpp"
#include "granflow/app/SteadyRun.hpp"
#include "granflow/app/Version.hpp"

namespace granflow::app::detail {
namespace {

namespace fs = std::filesystem;

// The messages between ranks; each carries one integer (a run's index in the plan, or 0).
enum Tag : int { kReady = 1, kPlanFailed = 2, kRun = 3, kDone = 4, kStop = 5, kInterrupt = 6 };

// How often a waiting rank looks for a message: runs last minutes to hours.
constexpr auto kPollInterval = std::chrono::milliseconds(20);

std::string quoted(const std::string& s) {
  std::ostringstream o;
  o << toml::value<std::string>(s);
  return o.str();
}

void writeOutcome(const fs::path& dir, const RunOutcome& o) {
  std::ostringstream s;
  s << std::setprecision(12) << "# granflow campaign: this run has finished (" << utcTimestamp() << ", granflow " << codeVersion() << ")\n"
    << "status = " << quoted(o.status) << "\nresult = " << quoted(o.result) << "\nreason = " << quoted(o.reason)
    << "\nwall_s = " << o.wallSeconds << "\nthread_s = " << o.threadSeconds << "\nsteps = " << o.steps << "\nspheres = " << o.spheres << "\nthreads = " << o.threads
    << "\ncpu_hours = " << o.cpuHours() << "\n";
  writeFileAtomic(dir / "outcome.toml", s.str());
}

struct Scheduler {
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<const CampaignRun*> pending;  // plan order
  std::map<std::string, bool> finished;     // id -> has an outcome
  std::size_t done = 0, total = 0;
  std::ostream* out = nullptr;

  // The first pending run whose parent has finished; nullptr when none is left, or once a
  // signal asked the campaign to stop.
  const CampaignRun* take() {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      if (pending.empty() || interruptSignal()) return nullptr;
      if (const CampaignRun* r = takeReady()) return r;
      changed.wait_for(lock, std::chrono::milliseconds(200));  // a signal does not notify
    }
  }
  // The same without waiting: nullptr when no pending run can start now.
  const CampaignRun* tryTake() {
    std::lock_guard<std::mutex> lock(mutex);
    return interruptSignal() ? nullptr : takeReady();
  }
  bool empty() {
    std::lock_guard<std::mutex> lock(mutex);
    return pending.empty();
  }
  void finish(const CampaignRun& r) {
    std::lock_guard<std::mutex> lock(mutex);
    finished[r.id] = true;
    ++done;
    changed.notify_all();
  }
  void say(const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex);
    *out << line << std::flush;
  }

 private:
  const CampaignRun* takeReady() {  // under the mutex
    for (auto it = pending.begin(); it != pending.end(); ++it)
      if ((*it)->parent.empty() || finished[(*it)->parent]) {
        const CampaignRun* r = *it;
        pending.erase(it);
        return r;
      }
    return nullptr;
  }
};

// Removes the final states no unfinished child needs any more.
void pruneFinalStates(const CampaignPlan& plan) {
  for (const auto& r : plan.runs) {
    const fs::path final = runDir(plan, r) / "final";
    if (!fs::exists(final)) continue;
    const bool needed = std::any_of(plan.runs.begin(), plan.runs.end(), [&](const CampaignRun& c) {
      return c.parent == r.id && !readOutcome(runDir(plan, c));
    });
    std::error_code ec;
    if (!needed) fs::remove_all(final, ec);
  }
}

std::string finishLine(const Scheduler& sched, const CampaignRun& r, const std::optional<RunOutcome>& o, const std::string& where) {
  std::ostringstream line;
  line << std::setprecision(4) << "  [" << sched.done << "/" << sched.total << "] " << r.id << where << ": ";
  if (!o) return line.str() + "no outcome (interrupted: it resumes from its checkpoint; else its log says why)\n";
  line << o->result;
  if (!o->reason.empty() && o->result == "error") line << " (" << o->reason << ")";
  line << ", " << o->wallSeconds << " s\n";
  return line.str();
}

std::string startLine(const CampaignPlan& plan, const CampaignRun& r, const std::string& where) {
  const bool resuming = !checkpointsNewestFirst(runDir(plan, r) / "checkpoints").empty();
  return "  start " + r.id + where + (resuming ? " (resuming)" : "") + "\n";
}

}  // namespace

RunOutcome executeRun(const CampaignPlan& plan, const CampaignRun& run, const CampaignOptions& options, CoreShare* cores) {
  const fs::path dir = runDir(plan, run);
  fs::create_directories(dir);
  removeStaleTemporaries(dir);  // of a process killed in the middle of a write of this run
  const Scene scene = runScene(plan, run);
  writeFileAtomic(dir / "scene.toml", scene.resolvedToml());
  std::string where = "pid " + std::to_string(::getpid());
  if (options.world && options.world->distributed())
    where += " on " + options.world->host() + " (MPI rank " + std::to_string(options.world->rank()) + ")";
  writeFileAtomic(dir / "running", where + " since " + utcTimestamp() + "\n");
  std::ofstream log(dir / "log.txt", std::ios::app);
  log << std::unitbuf;  // a batch user reads it while the run goes on
  log << "== " << utcTimestamp() << " granflow " << codeVersion() << ": campaign run " << run.id << " of " << plan.sceneFile.string() << "\n";
  const bool resume = !checkpointsNewestFirst(dir / "checkpoints").empty();
  // The started/ended pair around the whole run, whatever way it leaves.
  struct Busy {
    CoreShare* cores;
    explicit Busy(CoreShare* c) : cores(c) {
      if (cores) cores->started();
    }
    ~Busy() {
      if (cores) cores->ended();
    }
  } busy(cores);
  // The run's threads: threads_per_run, or what the workers' cores give it now (a line in its log
  // at each change from threads_per_run on).
  int runThreads = plan.threadsPerRun;
  setThreadCount(runThreads);
  const auto takeShare = [cores, &log, &plan, &runThreads] {
    const int n = cores ? cores->threadsPerRun() : plan.threadsPerRun;
    if (n == runThreads) return;
    runThreads = n;
    setThreadCount(n);
    log << utcTimestamp() << " threads: " << n << (n > plan.threadsPerRun ? " (cores of idle workers)" : " (every worker busy again)") << "\n";
  };
  takeShare();
  // A line in the log every progressInterval() of wall time (30 s): phase, time, rate, ETA, u, h, KE;
  // before it, the run takes its share of the cores.
  dem::ProgressHook progress = phaseProgress("", log, false);
  if (cores)
    progress = [&takeShare, inner = std::move(progress)](const dem::PhaseReport& r) {
      takeShare();
      inner(r);
    };
  const RunIo io{log, log, progress, "granflow campaign run " + plan.sceneFile.string() + " (run " + run.id + ")", {}};
  RunOutcome o;
  o.threads = plan.threadsPerRun;
  o.spheres = static_cast<double>(run.spheres);
  try {
    if (run.kind == RunKind::Hstop) {
      const HstopRunSummary s = runHstopScene(scene, resume, io);
      o.result = "bracketed";
      o.wallSeconds = s.result.wallSeconds;
      o.threadSeconds = s.threadSeconds;
      o.steps = static_cast<double>(s.costSteps);
    } else {
      SteadyRunOptions so;
      so.resume = resume;
      so.extend = options.extend;
      if (!resume && !run.parent.empty()) {
        const fs::path parentFinal = plan.dir / "runs" / run.parent / "final";
        if (checkpointsNewestFirst(parentFinal).empty()) {
          // The plan says this run continues its parent's flow; a cold start would be another
          // protocol (near h_stop it gives another u), so it fails instead, saying why.
          const auto p = readOutcome(plan.dir / "runs" / run.parent);
          throw InputError("its warm-start parent " + run.parent + " left no final state to start from (" +
                           (p ? "it " + p->status + ": " + p->result + (p->reason.empty() ? "" : ", " + p->reason) : std::string("it has no outcome")) +
                           "); rerun the parent (remove its directory) to run this one");
        }
        so.from = parentFinal.string();
      }
      const bool hasChildren = std::any_of(plan.runs.begin(), plan.runs.end(), [&](const CampaignRun& c) { return c.parent == run.id; });
      if (hasChildren) so.finalStateDir = dir / "final";
      const SteadyRunSummary s = runSteadyScene(scene, so, io);
      o.result = steadyStatusName(s.result.status);
      o.wallSeconds = s.result.wallSeconds;
      o.threadSeconds = s.threadSeconds;
      o.steps = static_cast<double>(s.costSteps);
    }
    o.status = o.result == "steady" || o.result == "bracketed" ? "done" : "failed";
    if (o.result == "stopped") o.reason = "the flow stopped (below h_stop at this angle?)";
    if (o.result == "not_steady") o.reason = "not steady by max_tau (its checkpoints are kept: --extend with a longer max_tau continues it)";
  } catch (const Interrupted& e) {
    // No outcome: the run is unfinished, and the next `campaign run` resumes it.
    log << e.what() << "\n";
    std::error_code ec;
    fs::remove(dir / "running", ec);
    o.status = "interrupted";
    o.result = "interrupted";
    o.reason = e.what();
    return o;
  } catch (const std::exception& e) {
    o.status = "failed";
    o.result = "error";
    o.reason = e.what();
    log << "failed: " << e.what() << "\n";
  }
  // The marker goes before the outcome is written: a process killed between the two leaves a run
  // with its checkpoints and no outcome, which the next `campaign run` resumes to the same
  // outcome; the other order could leave a finished run marked running (seen in the SIGKILL test).
  std::error_code ec;
  fs::remove(dir / "running", ec);
  writeOutcome(dir, o);
  // Finished: its result files are what is kept; a run that was not steady by max_tau keeps its
  // checkpoints, so that `--extend` can continue it.
  if (o.result != "not_steady") fs::remove_all(dir / "checkpoints", ec);
  return o;
}

void executeRuns(const CampaignPlan& plan, const std::vector<const CampaignRun*>& pending, const std::map<std::string, bool>& finished,
                 const CampaignOptions& options, std::ostream& out) {
  Scheduler sched;
  CoreShare cores(options.jobs, plan.threadsPerRun);
  sched.out = &out;
  sched.pending = pending;
  sched.finished = finished;
  sched.total = pending.size();
  auto worker = [&] {
    while (const CampaignRun* r = sched.take()) {
      sched.say(startLine(plan, *r, ""));
      const RunOutcome o = executeRun(plan, *r, options, &cores);
      sched.finish(*r);
      sched.say(finishLine(sched, *r, o.status == "interrupted" ? std::nullopt : std::optional<RunOutcome>(o), ""));
      pruneFinalStates(plan);
    }
  };
  std::vector<std::thread> workers;
  for (int k = 0; k < options.jobs; ++k) workers.emplace_back(worker);
  const MpiWorld* world = options.world;
  if (world && world->distributed()) {
    // This thread is rank 0's link to the others: it hands each free remote slot the first run
    // that can start, and finishes the runs they report done.
    std::vector<int> busy(static_cast<std::size_t>(world->size()), 0);
    int running = 0;
    bool forwarded = false;
    for (;;) {
      // A signal to rank 0 stops every rank's runs at their next sample (with a checkpoint).
      if (interruptSignal() && !forwarded) {
        for (int rank = 1; rank < world->size(); ++rank) world->send(rank, kInterrupt, interruptSignal());
        forwarded = true;
      }
      for (int rank = 1; rank < world->size(); ++rank)
        while (busy[static_cast<std::size_t>(rank)] < options.jobs) {
          const CampaignRun* r = sched.tryTake();
          if (!r) break;
          sched.say(startLine(plan, *r, " on rank " + std::to_string(rank)));
          world->send(rank, kRun, static_cast<int>(r - plan.runs.data()));
          ++busy[static_cast<std::size_t>(rank)];
          ++running;
        }
      bool heard = false;
      while (const auto m = world->poll()) {
        heard = true;
        if (m->tag != kDone || m->value < 0 || static_cast<std::size_t>(m->value) >= plan.runs.size()) continue;
        const CampaignRun& r = plan.runs[static_cast<std::size_t>(m->value)];
        --busy[static_cast<std::size_t>(m->from)];
        --running;
        sched.finish(r);
        sched.say(finishLine(sched, r, readOutcome(runDir(plan, r)), " on rank " + std::to_string(m->from)));
        pruneFinalStates(plan);
      }
      if (running == 0 && (sched.empty() || interruptSignal())) break;
      if (!heard) std::this_thread::sleep_for(kPollInterval);
    }
  }
  for (auto& w : workers) w.join();
}

void awaitRanks(const MpiWorld& world) {
  std::vector<bool> ready(static_cast<std::size_t>(world.size()), false);
  int waiting = world.size() - 1;
  std::vector<int> failed;
  while (waiting > 0) {
    const auto m = world.poll();
    if (!m) {
      std::this_thread::sleep_for(kPollInterval);
      continue;
    }
    if ((m->tag != kReady && m->tag != kPlanFailed) || ready[static_cast<std::size_t>(m->from)]) continue;
    ready[static_cast<std::size_t>(m->from)] = true;
    --waiting;
    if (m->tag == kPlanFailed) failed.push_back(m->from);
  }
  if (!failed.empty()) {
    releaseRanks(world);
    throw InputError("MPI rank " + std::to_string(failed.front()) + (failed.size() > 1 ? " and " + std::to_string(failed.size() - 1) + " other(s)" : "") +
                     " could not read the campaign scene that rank 0 read (its error is above; a file system the ranks do not "
                     "share?); nothing was run");
  }
}

void releaseRanks(const MpiWorld& world) {
  for (int rank = 1; rank < world.size(); ++rank) world.send(rank, kStop, 0);
}

void reportPlanFailure(const MpiWorld& world) {
  if (world.rank() > 0) world.send(0, kPlanFailed, 0);
}

void serveRuns(const CampaignPlan& plan, const CampaignOptions& options) {
  const MpiWorld& world = *options.world;
  world.send(0, kReady, 0);
  // The link thread (this one) queues what rank 0 sends; options.jobs workers run it.
  CoreShare cores(options.jobs, plan.threadsPerRun);
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<int> queue, done;
  bool stop = false;
  auto worker = [&] {
    for (;;) {
      int index = -1;
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return stop || !queue.empty(); });
        if (queue.empty()) return;
        index = queue.front();
        queue.erase(queue.begin());
      }
      executeRun(plan, plan.runs[static_cast<std::size_t>(index)], options, &cores);
      std::lock_guard<std::mutex> lock(mutex);
      done.push_back(index);
    }
  };
  std::vector<std::thread> workers;
  for (int k = 0; k < options.jobs; ++k) workers.emplace_back(worker);
  for (bool stopping = false; !stopping;) {
    bool heard = false;
    while (const auto m = world.poll()) {
      heard = true;
      if (m->tag == kStop) stopping = true;
      if (m->tag == kInterrupt && !interruptSignal()) requestInterrupt(m->value);
      if (m->tag == kRun && m->value >= 0 && static_cast<std::size_t>(m->value) < plan.runs.size()) {
        std::lock_guard<std::mutex> lock(mutex);
        queue.push_back(m->value);
        changed.notify_one();
      }
    }
    std::vector<int> finished;
    {
      std::lock_guard<std::mutex> lock(mutex);
      finished.swap(done);
    }
    for (int index : finished) world.send(0, kDone, index);
    if (!heard && finished.empty()) std::this_thread::sleep_for(kPollInterval);
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    stop = true;  // rank 0 sends stop only once every run it sent has been reported done
  }
  changed.notify_all();
  for (auto& w : workers) w.join();
}

}  // namespace granflow::app::detail
