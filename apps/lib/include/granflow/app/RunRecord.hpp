#pragma once
// What every output file records about the run that made it: the command, the resolved
// scene, the code version, the thread count, the wall time and the date.
#include <chrono>
#include <map>
#include <string>

namespace granflow::app {

/// OpenMP threads a parallel region would use now (1 without OpenMP).
int threadCount();
/// Sets the OpenMP threads of the parallel regions this thread opens from now on (a campaign
/// worker's run takes the cores of idle workers), keeping count in threadTimeOfThisThread().
void setThreadCount(int threads);
/// Thread-seconds of this thread so far: its wall time times its OpenMP thread count,
/// integrated from its first call (a count changed other than by setThreadCount counts from when
/// this sees it).
double threadTimeOfThisThread();
/// The current time in UTC, ISO 8601 ("2026-12-16T15:46:21Z"), as every output records it.
std::string utcTimestamp();

class CsvWriter;
class Hdf5Writer;

class RunRecord {
 public:
  RunRecord(std::string command, std::string sceneToml);
  /// Wall time of this process since the record was made.
  double wallSeconds() const;
  /// A resumed run: the thread-seconds of the processes before this one. A run's thread count
  /// may change on resume (another threads_per_run) and while it runs (a campaign lends it idle
  /// workers' cores), so its CPU cost is integrated, not wall time x one count.
  void continueCost(double threadSecondsBefore);
  /// The run's CPU cost so far in thread-seconds: the processes before this one, and this one's
  /// wall time since the record was made times its thread count (threadTimeOfThisThread). Call
  /// it from the thread that made the record.
  double threadSeconds() const;
  /// Attributes on `object` (e.g. "/"): command, scene, code_version, threads, wall_time_s, created.
  void write(Hdf5Writer& h5, const std::string& object) const;
  /// The same as text fields (for GeoTIFF tags and other key-value metadata).
  std::map<std::string, std::string> fields() const;
  /// The same as '#' comment lines.
  void write(CsvWriter& csv) const;
  /// Those lines as text ("# granflow ...\n# command: ...\n"), for CSVs built by hand.
  std::string csvComments() const;
  const std::string& command() const { return command_; }
  const std::string& scene() const { return scene_; }

 private:
  std::string command_, scene_, created_;
  std::chrono::steady_clock::time_point start_;
  double threadSecondsBefore_ = 0.0;
  double threadTimeAtStart_ = 0.0;  ///< threadTimeOfThisThread() when the record was made
};

}  // namespace granflow::app
