#pragma once
// What every output file records about the run that made it: the command, the resolved
// scene, the code version, the thread count, the wall time and the date.
#include <chrono>
#include <map>
#include <string>

namespace granflow::app {

/// OpenMP threads a parallel region would use now (1 without OpenMP).
int threadCount();
/// The current time in UTC, ISO 8601 ("2026-12-16T15:46:21Z"), as every output records it.
std::string utcTimestamp();

class CsvWriter;
class Hdf5Writer;

class RunRecord {
 public:
  RunRecord(std::string command, std::string sceneToml);
  /// Wall time of this process since the record was made.
  double wallSeconds() const;
  /// A resumed run: its wall time (all processes) and thread-seconds when this process took it
  /// over. A campaign may resume a run with another threads_per_run, so its CPU cost is summed
  /// process by process, each at its own thread count.
  void continueCost(double runWallSeconds, double threadSecondsBefore);
  /// Thread-seconds (wall time x threads, summed over the run's processes) when the run's wall
  /// time (all processes) is `runWallSeconds`.
  double threadSeconds(double runWallSeconds) const;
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
  double runWallBefore_ = 0.0, threadSecondsBefore_ = 0.0;
};

}  // namespace granflow::app
