#pragma once
// A release run to rest, with what hazard users read from it: front and rear against time,
// snapshots, maximum depth and speed envelopes, arrival times at stations, the deposit.
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "granflow/shallow/Diagnostics.hpp"
#include "granflow/shallow/Integrator.hpp"

namespace granflow::shallow {

struct RunoutOptions {
  double endTime = 120.0;                ///< s: never run past this
  /// Stop once the kinetic energy, after its peak, falls below this fraction of the peak
  /// (0: only static equilibrium or endTime stop the run).
  double stopKineticFraction = 1e-6;
  double outputInterval = 1.0;           ///< s between snapshots
  double coveredDepth = 1e-4;            ///< m: a station is reached when h exceeds this
  double edgeVolumeFraction = 0.01;      ///< volume beyond the front (behind the rear)
  std::vector<double> stations;          ///< s positions (m) for arrival times
  /// Off: no snapshots are kept (a Monte Carlo study needs only the summary and the time
  /// series; a lab run's 200 snapshots are megabytes allocated and freed per run).
  bool recordSnapshots = true;
};

struct RunoutRecord {
  std::vector<double> snapshotTimes;
  std::vector<std::vector<double>> snapshotDepth, snapshotVelocity;
  // Time series, sampled at outputInterval / 20 and at the end.
  std::vector<double> time, front, rear, volume, outflow, kineticEnergy, maxSpeed;
  std::vector<double> maxDepthEnvelope, maxSpeedEnvelope;  ///< per cell
  std::vector<double> arrivalTime;  ///< per station; NaN if never reached
  FlowDiagnostics initial, final;
  double stopTime = 0.0;
  std::string stopReason;  ///< "static equilibrium", "kinetic energy", "end time"
  /// Mass that left the mesh: when it began (NaN: never) and through which end ("downslope",
  /// "upslope" or "both"; the end whose outer cell held mass when the outflow grew).
  double outflowStart = std::numeric_limits<double>::quiet_NaN();
  std::string outflowThrough;
  double peakKineticEnergy = 0.0;  ///< largest kinetic energy of the run
  IntegratorStatistics statistics;
};

/// Runs the integrator from its current state. `progress(t, now)` is called after every step
/// with the state's diagnostics.
RunoutRecord runRunout(TimeIntegrator& integrator, const RunoutOptions& options,
                       const std::function<void(double t, const FlowDiagnostics& now)>& progress = {});

}  // namespace granflow::shallow

namespace granflow::shallow {

/// The angles of a runout, one definition for 1-D and 2-D (docs/terrain.md):
///   angle of reach (Heim's Fahrboeschung) = atan(drop from the top of the release to the
///     farthest point the flow reached / the horizontal distance between them);
///   travel angle = atan(drop of the centre of mass / its horizontal travel), whose tangent is
///     the mean effective friction coefficient of the run.
/// atan(drop / horizontal) in degrees; 0 for no horizontal travel.
double runoutAngleDeg(double drop, double horizontal);

/// The numbers a runout study reports. Horizontal distances and drops come from the
/// topography's x(s) and z(s). The top of the release is its rear, the farthest point reached
/// the deposit's front (both at the run's edge volume fraction, robust to a thin layer).
struct RunoutSummary {
  double frontInitial = 0.0, frontFinal = 0.0;   ///< s, m
  double runoutDistance = 0.0;   ///< horizontal travel of the front, m
  double depositLength = 0.0;    ///< front - rear of the final deposit along s, m
  double maxThickness = 0.0;     ///< m
  double comTravel = 0.0;        ///< horizontal travel of the centre of mass, m
  double angleOfReachDeg = 0.0;  ///< from the rear of the release to the front of the deposit
  double travelAngleDeg = 0.0;   ///< of the centre of mass
  double stopTime = 0.0;         ///< s
  double volumeError = 0.0;      ///< (V_final + V_out - V_0) / V_0
  /// Honest stops: the fraction of the release that left the mesh (the runout is then a lower
  /// bound: the front left with it), and whether the mass was at rest when the run ended (a run
  /// that reached its end time still moving has not run out).
  double outflowFraction = 0.0;
  bool lowerBound = false;
  bool atRest = true;
  double finalMaxSpeed = 0.0;        ///< m/s
  double finalKineticFraction = 0.0; ///< final kinetic energy / its peak
};

RunoutSummary summarize(const Topography& topography, const Mesh& mesh, const RunoutRecord& record,
                        const std::vector<double>& initialDepth, const std::vector<double>& finalDepth);

}  // namespace granflow::shallow
