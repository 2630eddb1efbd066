#pragma once
// `granflow compare`: one release scenario for a list of aspect ratios, each with seeded
// Monte Carlo error bars over the calibration's uncertainty and the user's uncertainty in
// release volume and particle diameter. Draw k uses the same random numbers for every AR
// (common random numbers), so differences between ARs are not blurred by sampling noise.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "granflow/app/RunoutScenario.hpp"

namespace granflow::app {

class Scene;

struct CompareOptions {
  std::vector<double> ars;
  int samples = 32;
  unsigned long long seed = 1;
  bool calibrationUncertainty = true;
  double volumeRelErr = 0.05, dRelErr = 0.1;
  static CompareOptions fromScene(const Scene& scene);
};

/// The numbers compared across AR.
struct CompareMetrics {
  double runout = 0.0, depositLength = 0.0, maxThickness = 0.0, comTravel = 0.0, angleOfReach = 0.0,
         stopTime = 0.0;
  static const std::vector<std::string>& names();  ///< in the order of values()
  std::vector<double> values() const;
};

struct MetricStatistics {
  double mean = 0.0, sd = 0.0, p05 = 0.0, p95 = 0.0;
};
/// Mean, sample standard deviation and the 5th and 95th percentiles (linear interpolation).
MetricStatistics metricStatistics(std::vector<double> values);

/// Monte Carlo draw k: a calibration and the release volume and particle diameter factors
/// (lognormal, mean 1), the same for every AR (common random numbers).
struct CompareDraw {
  std::shared_ptr<const flowrule::Calibration> calibration;
  double volumeFactor = 1.0, dFactor = 1.0;
};
std::vector<CompareDraw> compareDraws(const CompareOptions& options, const std::shared_ptr<const flowrule::Calibration>& nominal);

/// Refuses (compare.ar_list) an AR the calibration does not cover (unless calibration.extrapolate).
void checkCompareArs(const Scene& scene, const SceneCalibration& calibration, const CompareOptions& options);
/// Whether the law has a beta to hold fixed (eq7, pouliquen_forterre).
bool hasFlowRuleBeta(const flowrule::FrictionLawSpec& spec);
/// Runs task(0) .. task(tasks - 1) in parallel (OpenMP, one task at a time per thread) with a
/// progress line; after the loop throws Interrupted if a signal stopped it (the tasks left are
/// skipped), or InputError with the first task's failure.
void runCompareTasks(long tasks, bool showProgress, const std::function<void(long task)>& task);
/// Per metric (in the order of Metrics::names()), the statistics over the samples.
template <class Metrics>
std::vector<MetricStatistics> statisticsPerMetric(const std::vector<Metrics>& samples) {
  std::vector<MetricStatistics> out;
  for (std::size_t m = 0; m < Metrics::names().size(); ++m) {
    std::vector<double> v;
    for (const auto& s : samples) v.push_back(s.values()[m]);
    out.push_back(metricStatistics(v));
  }
  return out;
}

struct CompareArResult {
  double AR = 1.0;
  RunoutResult nominal;
  CompareMetrics nominalMetrics;
  /// Nominal run with beta held at the first AR's value: the difference to nominalMetrics is
  /// what beta(AR) does; the rest of the change from the first AR is theta1, theta2, A.
  CompareMetrics fixedBetaMetrics;
  double beta = 0.0, betaFixed = 0.0;
  std::vector<CompareMetrics> samples;
  std::vector<MetricStatistics> statistics;  ///< per metric, over the samples
  int stoppedByEndTime = 0;                  ///< runs (nominal + samples) that hit t_end still moving
  int lostMass = 0;                          ///< runs (nominal + samples) whose mass partly left the mesh
  /// Per sample: hit t_end still moving (its metrics are those of the front then) / lost mass
  /// (its runout is a lower bound). Such samples stay in the statistics, and are counted.
  std::vector<char> sampleNotAtRest, sampleLostMass;
};

struct CompareResult {
  std::vector<CompareArResult> perAR;
  long runs = 0;
  double wallSeconds = 0.0;
  int threads = 1;
};

/// Runs every (AR, sample) in parallel (OpenMP). Throws InputError for an AR the calibration
/// does not cover (unless calibration.extrapolate).
CompareResult runCompare(const Scene& scene, const RunoutScenario& base, const CompareOptions& options,
                         bool showProgress);

void writeCompare(OutputStage& stage, const RunoutScenario& base, const CompareOptions& options,
                  const CompareResult& result, const RunRecord& record);

}  // namespace granflow::app
