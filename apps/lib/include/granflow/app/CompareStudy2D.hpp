#pragma once
// `granflow compare` on a 2-D scene (an analytic surface or a raster DEM): per AR the path
// quantities with Monte Carlo bands, and exceedance-probability maps: the fraction of the
// samples in which a cell's peak depth passed the arrival threshold. The draws are those of the
// 1-D compare (CompareStudy.hpp: calibration, release volume, particle diameter; common random
// numbers across AR).
#include <string>
#include <vector>

#include "granflow/app/CompareStudy.hpp"
#include "granflow/app/Runout2D.hpp"

namespace granflow::app {

struct CompareMetrics2D {
  double reachLength = 0.0, angleOfReach = 0.0, travelAngle = 0.0, depositArea = 0.0, maxThickness = 0.0,
         stopTime = 0.0, outflowFraction = 0.0;
  static const std::vector<std::string>& names();  ///< in the order of values()
  std::vector<double> values() const;
  static CompareMetrics2D of(const shallow::RunoutSummary2D& s);
};

struct CompareArResult2D {
  double AR = 1.0, beta = 0.0, betaFixed = 0.0;
  CompareMetrics2D nominal;
  /// The nominal run with beta held at the first AR's value: the difference to `nominal` is what
  /// beta(AR) does; the rest of the change from the first AR is theta1, theta2, A.
  CompareMetrics2D fixedBeta;
  std::vector<double> nominalPeakDepth;   ///< per cell, m
  std::vector<CompareMetrics2D> samples;
  std::vector<MetricStatistics> statistics;  ///< per metric, over the samples
  std::vector<double> exceedance;            ///< per cell: fraction of the samples with peak depth > threshold
  int notAtRest = 0, lostMass = 0;           ///< runs (nominal + samples)
};

struct CompareResult2D {
  std::vector<CompareArResult2D> perAR;
  long runs = 0;
  double wallSeconds = 0.0, threshold = 0.0;
  int threads = 1;
};

/// Runs every (AR, sample) in parallel (OpenMP over runs; each run on one thread).
CompareResult2D runCompare2D(const Scene& scene, const Runout2DScenario& base, const CompareOptions& options, bool showProgress);

/// compare.csv, compare.h5, and on a DEM exceedance_AR<ar>.tif/.asc/.prj and peak_depth_AR<ar>.*.
void writeCompare2D(OutputStage& stage, const Runout2DScenario& base, const CompareOptions& options,
                    const CompareResult2D& result, const RunRecord& record);

}  // namespace granflow::app
