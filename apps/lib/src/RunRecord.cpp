#include "granflow/app/RunRecord.hpp"

#include <map>

#include <ctime>
#include <sstream>
#include <vector>

#include "granflow/app/CsvTable.hpp"
#include "granflow/app/Hdf5File.hpp"
#include "granflow/app/Version.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace granflow::app {

int threadCount() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

namespace {

// This thread's integral of wall time x OpenMP threads, and the count it is at.
struct ThreadClock {
  bool started = false;
  int threads = 1;
  double accumulated = 0.0;
  std::chrono::steady_clock::time_point since;
  double now() {
    const auto t = std::chrono::steady_clock::now();
    const int current = threadCount();
    if (!started) {
      started = true;
      threads = current;
      since = t;
    }
    accumulated += std::chrono::duration<double>(t - since).count() * threads;
    since = t;
    threads = current;
    return accumulated;
  }
};
thread_local ThreadClock clock_;

}  // namespace

void setThreadCount(int threads) {
  clock_.now();  // the time so far at the old count
#ifdef _OPENMP
  omp_set_num_threads(threads);
#else
  (void)threads;
#endif
  clock_.now();
}

double threadTimeOfThisThread() { return clock_.now(); }

std::string utcTimestamp() {
  const std::time_t now = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buf;
}

RunRecord::RunRecord(std::string command, std::string sceneToml)
    : command_(std::move(command)), scene_(std::move(sceneToml)), created_(utcTimestamp()), start_(std::chrono::steady_clock::now()),
      threadTimeAtStart_(threadTimeOfThisThread()) {}

double RunRecord::wallSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void RunRecord::continueCost(double threadSecondsBefore) { threadSecondsBefore_ = threadSecondsBefore; }

double RunRecord::threadSeconds() const { return threadSecondsBefore_ + threadTimeOfThisThread() - threadTimeAtStart_; }

std::map<std::string, std::string> RunRecord::fields() const {
  std::ostringstream wall;
  wall << wallSeconds();
  return {{"command", command_},   {"scene", scene_},
          {"code_version", std::string(codeVersion())}, {"threads", std::to_string(threadCount())},
          {"wall_time_s", wall.str()}, {"created", created_}};
}

void RunRecord::write(Hdf5Writer& h5, const std::string& object) const {
  h5.attribute(object, "command", command_);
  h5.attribute(object, "scene", scene_);
  h5.attribute(object, "code_version", std::string(codeVersion()));
  h5.attribute(object, "threads", static_cast<double>(threadCount()));
  h5.attribute(object, "wall_time_s", wallSeconds());
  h5.attribute(object, "created", created_);
}

namespace {
std::vector<std::string> provenanceLines(const std::string& created, double wall, const std::string& command) {
  std::ostringstream s;
  s << "granflow " << codeVersion() << ", " << created << ", threads " << threadCount() << ", wall time " << wall << " s";
  return {s.str(), "command: " + command};
}
}  // namespace

void RunRecord::write(CsvWriter& csv) const {
  for (const auto& line : provenanceLines(created_, wallSeconds(), command_)) csv.comment(line);
}

std::string RunRecord::csvComments() const {
  std::string text;
  for (const auto& line : provenanceLines(created_, wallSeconds(), command_)) text += "# " + line + "\n";
  return text;
}

}  // namespace granflow::app
