#pragma once
// What a run will cost, known before it starts: a DEM run's particles and engine steps (the
// cost model of the campaign planner, also printed by dem, hstop and steady before they
// start), and the limits beyond which a run is refused as impossible on any machine it could
// be given: a chute that does not fit in memory, or a run of more than kMaxCpuHours.
#include <cstddef>
#include <string>

#include "granflow/app/Scene.hpp"

namespace granflow::app {

enum class DemProtocol { Run, Hstop, Steady };

struct DemCost {
  std::size_t bodies = 0, spheres = 0;  ///< flowing bodies and their spheres (the cost; the base's are fixed)
  bool rods = false;
  double dt = 0.0;                                  ///< tau
  double estimatedSteps = 0.0, maximumSteps = 0.0;  ///< expected and at most
  double rate = 0.0;                                ///< sphere-steps/s of one thread (the preset's reference)
  double cpuHours(double steps) const { return steps * static_cast<double>(spheres) / rate / 3600.0; }
};

/// A chute larger than this is refused: state and neighbour lists take about 1 kB a sphere
/// (0.72 kB measured for 3.5e5 spheres raining), so 1e7 spheres fill half of a 24 GB machine.
inline constexpr double kMaxSpheres = 1e7;
/// A single run expected to take longer than this on one thread is refused.
inline constexpr double kMaxCpuHours = 1e4;

/// The cost of `protocol` on the scene's chute (warm: a steady run that starts from a flowing state).
/// Builds no chute; throws InputError for a chute beyond kMaxSpheres, naming the keys.
DemCost estimateDemCost(const Scene& scene, DemProtocol protocol, bool warm = false);

/// Throws InputError when the expected cost exceeds kMaxCpuHours, naming what sets it.
void refuseImpossibleCost(const Scene& scene, DemProtocol protocol, const DemCost& cost);

/// "estimated cost: 1097 spheres x 3.5e7 steps = 3.8e10 sphere-steps, about 0.56 CPU-h at the paper preset's 1.9e7 sphere-steps/s (at most 2.4)".
std::string costLine(const DemCost& cost, const std::string& preset);

struct RunoutScenario;

/// The runout's cost if it runs to t_end_s (most stop at rest long before): cells x steps, with
/// steps from the CFL step at the fastest the release can move (free fall down the whole drop).
struct RunoutCost {
  double cells = 0.0, steps = 0.0;
  double snapshotValues = 0.0;  ///< doubles the snapshots hold (depth and velocity per cell)
  double seconds() const { return cells * steps / kRunoutCellStepsPerSecond; }
  /// ssprk3 on one core, measured here on examples/runout_lab.toml (9.5e5 cell-steps in 0.155 s).
  static constexpr double kRunoutCellStepsPerSecond = 6e6;
};
/// Beyond these a runout is refused: snapshots of more than 4 GB, or more than ~200 days to t_end_s.
inline constexpr double kMaxSnapshotValues = 5e8;
inline constexpr double kMaxRunoutCellSteps = 1e14;
/// A runout whose bound exceeds this many cell-steps (minutes) says so before it starts.
inline constexpr double kReportRunoutCellSteps = 1e9;

/// Refuses (InputError naming the key) a runout beyond the limits above.
RunoutCost estimateRunoutCost(const Scene& scene, const RunoutScenario& sc);
std::string costLine(const RunoutCost& cost);

}  // namespace granflow::app
