#pragma once
// A 2-D release run to rest, with what hazard users read from it: snapshots of h, u, v, the
// peak-depth and peak-speed maps, time series (volume, outflow per edge, kinetic energy, the
// front along the path), and the summary quantities of the 1-D runout.
#include <array>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "granflow/shallow/Integrator2D.hpp"
#include "granflow/shallow/RunoutSimulation.hpp"

namespace granflow::shallow {

/// Where along the path a point (x, y) lies (m, horizontal), e.g. a surface's fall-line
/// coordinate xi; and its elevation for drops.
struct RunoutPath {
  std::function<double(double x, double y)> along;
};

struct RunoutRecord2D {
  std::vector<double> snapshotTimes;
  std::vector<std::vector<double>> snapshotDepth, snapshotU, snapshotV;  ///< full grid, row-major
  // Time series at outputInterval / 20 and at the end.
  std::vector<double> time, front, volume, outflow, kineticEnergy, maxSpeed, wetArea;
  std::vector<int> activeTiles;
  /// Per grid cell: the largest h (m), and the largest speed along the bed (m/s) while h exceeds
  /// the arrival depth (RunoutOptions::coveredDepth: a thin film's speed is no hazard).
  std::vector<double> peakDepth, peakSpeed;
  /// Per grid cell: the first time (s) h exceeded the arrival depth; NaN if never.
  std::vector<double> arrivalTime;
  std::array<double, kBoundaries> outflowByBoundary{};
  double stopTime = 0.0;
  std::string stopReason;  ///< "static equilibrium", "kinetic energy", "end time"
  double outflowStart = std::numeric_limits<double>::quiet_NaN();
  double peakKineticEnergy = 0.0;
  long resizes = 0;
  IntegratorStatistics statistics;
};

/// The state's integrals: volume (m^3, true volume = sum H dA), kinetic energy
/// (sum H |V|^2 / 2 dA per unit density, m^5/s^2), the front (largest `along` of a cell deeper
/// than `threshold`), the largest speed along the bed, the wet area (m^2, horizontal).
struct FlowDiagnostics2D {
  double volume = 0.0, outflow = 0.0, kineticEnergy = 0.0, front = 0.0, maxSpeed = 0.0, wetArea = 0.0;
};
FlowDiagnostics2D diagnose2D(const ShallowModel2D& model, const double* U, const RunoutPath& path, double threshold);

RunoutRecord2D runRunout2D(ErkIntegrator2D& integrator, const RunoutOptions& options, const RunoutPath& path,
                           const std::function<void(double t, const FlowDiagnostics2D& now)>& progress = {});

// The angles of runoutAngleDeg (RunoutSimulation.hpp), distances along the path. The top of the
// release is its highest cell; the farthest point reached, the cell farthest along the path whose
// peak depth exceeded the arrival depth.
struct RunoutSummary2D {
  double frontInitial = 0.0, frontFinal = 0.0;  ///< along the path, m (horizontal)
  double runoutDistance = 0.0;                   ///< front travel, m (horizontal)
  double releaseTopAlong = 0.0, releaseTopZ = 0.0;  ///< the highest release cell: along the path (m), elevation (m)
  double reachAlong = 0.0, reachZ = 0.0;  ///< the farthest cell along the path whose peak depth exceeded the threshold
  double reachLength = 0.0;               ///< reachAlong - releaseTopAlong, m (horizontal)
  double travelAngleDeg = 0.0;            ///< the centre of mass's
  double comDrop = 0.0;                   ///< m
  double depositVolume = 0.0;             ///< true volume left on the grid at the end, m^3
  double maxThickness = 0.0;                     ///< m, normal to the bed
  double depositArea = 0.0;                      ///< m^2 (horizontal) deeper than the threshold
  double comTravel = 0.0;                        ///< horizontal travel of the centre of mass, m
  double angleOfReachDeg = 0.0;  ///< from the top of the release to the farthest point reached
  double stopTime = 0.0;
  double volumeError = 0.0;      ///< (V_final + V_out - V_0) / V_0
  double volume = 0.0;           ///< released volume, m^3 (true volume, sum h / cos(theta) dA)
  double volumeNormal = 0.0;     ///< sum h dA: what a thickness taken as vertical would give, m^3
  double outflowFraction = 0.0;
  bool lowerBound = false, atRest = true;
  double finalMaxSpeed = 0.0, finalKineticFraction = 0.0;
};

/// From the initial and final thickness fields (full grid, m).
RunoutSummary2D summarize2D(const Grid2D& grid, const Surface& surface, const RunoutPath& path,
                            const RunoutRecord2D& record, const std::vector<double>& initialDepth,
                            const std::vector<double>& finalDepth, double threshold);

}  // namespace granflow::shallow
