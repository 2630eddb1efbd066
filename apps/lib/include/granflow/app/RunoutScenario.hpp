#pragma once
// A runout scene ([topography] [release] [material] [calibration] [model] [numerics] [run])
// turned into the shallow solver's objects, checked against each other; and its outputs.
#include <memory>
#include <string>
#include <vector>

#include "granflow/app/CalibrationIO.hpp"
#include "granflow/app/RunCost.hpp"
#include "granflow/shallow/Integrator.hpp"
#include "granflow/shallow/Release.hpp"
#include "granflow/shallow/RunoutSimulation.hpp"
#include "granflow/shallow/Topography.hpp"

namespace granflow::app {

class OutputStage;
class RunRecord;
class Scene;

struct RunoutScenario {
  std::shared_ptr<const shallow::Topography> topography;
  std::string profileDigest;  ///< kind = "profile": fileDigest of the profile CSV (recorded in outputs)
  SceneCalibration calibration;
  flowrule::FrictionLawSpec frictionSpec;
  std::shared_ptr<const flowrule::FrictionLaw> friction;
  shallow::Mesh mesh;
  shallow::Release release;
  shallow::ModelParameters model;
  shallow::SpatialScheme scheme;
  shallow::TimeOptions time;
  shallow::RunoutOptions run;
  RunoutCost cost;  ///< its bound to t_end_s, found (and checked against the limits) when built
  /// The sections a runout reads (output included).
  static const std::vector<std::string>& sections();
};

/// What 1-D and 2-D runouts read alike: the calibration, the friction law, the model
/// parameters ([model], [material] d_m), the scheme and the time stepping ([numerics]; the
/// absolute tolerance is the caller's, it scales with the release).
struct RunoutPhysics {
  SceneCalibration calibration;
  flowrule::FrictionLawSpec frictionSpec;
  std::shared_ptr<const flowrule::FrictionLaw> friction;
  shallow::ModelParameters model;
  shallow::SpatialScheme scheme;
  shallow::TimeOptions time;
};
RunoutPhysics runoutPhysics(const Scene& scene);
/// [run]'s end time, stopping rule and output interval.
shallow::RunoutOptions runoutStopping(const Scene& scene);

/// Throws InputError naming the scene key for inconsistent values (a release outside the
/// topography, a station off the mesh, a missing profile file, AR outside the calibration).
RunoutScenario buildRunoutScenario(const Scene& scene);

struct RunoutResult {
  shallow::RunoutRecord record;
  shallow::RunoutSummary summary;
  std::vector<double> initialDepth, finalDepth;
  double wallSeconds = 0.0;
};

/// Runs the scenario (with a progress line on a terminal when `showProgress`).
RunoutResult runScenario(const RunoutScenario& scenario, bool showProgress);

/// runout.h5, summary.csv, timeseries.csv, deposit.csv, stations.csv into the stage.
/// One sentence on how the run ended: at rest or not (speed, kinetic energy), and the mass that
/// left the mesh (how much, when, through which end), which makes the runout a lower bound.
std::string honestStops(const RunoutResult& result);
/// The first half of that sentence, shared by 1-D and 2-D runs: at rest (and why), or NOT AT REST
/// at t_end_s with its speed and kinetic energy.
std::string restSentence(bool atRest, const std::string& stopReason, double stopTime, double finalMaxSpeed,
                         double finalKineticFraction);

void writeRunout(OutputStage& stage, const RunoutScenario& scenario, const RunoutResult& result,
                 const RunRecord& record);

}  // namespace granflow::app
