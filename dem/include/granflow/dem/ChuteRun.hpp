#pragma once
// `granflow dem`'s sequence on a chute, as a resumable state machine like the other protocols
// (ChuteProtocols.hpp): pluviation at theta = 0 until the bed is at rest (the one rest test:
// kRestKePerParticle at kRestChecks checks kRestCheckTau apart) or settleMaxTau, an optional
// acceleration at accelerateAngleDeg, then the flow at theta. A time series of kinetic energy,
// mean velocity and thickness is sampled every sampleIntervalTau (every kRestCheckTau in the
// pluviation, where each sample is a rest check).
#include <array>
#include <functional>
#include <vector>

#include "granflow/dem/Chute.hpp"
#include "granflow/dem/ChuteProtocols.hpp"
#include "granflow/dem/DemEngine.hpp"

namespace granflow::dem {

struct ChuteRunSpec {
  double settleMaxTau = 200.0;
  double accelerateAngleDeg = 60.0;
  double accelerateTau = 16.0;  ///< 0: no acceleration phase
  double thetaDeg = 25.0;
  double flowTau = 100.0;       ///< time at theta
  double sampleIntervalTau = 0.5;
};

enum class ChutePhase { Pluviation = 0, Acceleration = 1, Flow = 2 };
/// "pluviation", "acceleration" or "flow".
const char* chutePhaseName(ChutePhase phase);

/// Where a chute run is, beyond its engine (with the engine's state, enough to continue it bit for bit).
struct ChuteRunProgress {
  ChutePhase phase = ChutePhase::Pluviation;
  long stepInPhase = 0;
  int quiet = 0;          ///< consecutive at-rest checks in the pluviation
  double settledH = 0.0;  ///< H = 2<z> once the pluviation is over (0 before)
  std::vector<double> t, ke, u, h, phaseOf;  ///< time series so far (ke per flowing particle)
};

/// The gravity of a phase (an engine built with it continues bit for bit).
std::array<double, 3> chuteGravity(const ChuteRunSpec& spec, ChutePhase phase);

/// Called after every sample with the engine and the progress (snapshots, checkpoints); may throw.
using ChuteSampleHook = std::function<void(const DemEngine& engine, const ChuteRunProgress& progress)>;

/// Runs (or continues) the sequence on `engine` from `progress`, which ends where the run ends.
void runChute(const Chute& chute, DemEngine& engine, const ChuteRunSpec& spec, ChuteRunProgress& progress,
              const ProgressHook& hook = {}, const ChuteSampleHook& onSample = {});

}  // namespace granflow::dem
