#include "granflow/dem/ChuteRun.hpp"

#include "PhaseRunner.hpp"

namespace granflow::dem {

const char* chutePhaseName(ChutePhase phase) {
  switch (phase) {
    case ChutePhase::Pluviation: return "pluviation";
    case ChutePhase::Acceleration: return "acceleration";
    case ChutePhase::Flow: break;
  }
  return "flow";
}

std::array<double, 3> chuteGravity(const ChuteRunSpec& spec, ChutePhase phase) {
  switch (phase) {
    case ChutePhase::Pluviation: return tiltedGravity(0.0);
    case ChutePhase::Acceleration: return tiltedGravity(spec.accelerateAngleDeg);
    case ChutePhase::Flow: break;
  }
  return tiltedGravity(spec.thetaDeg);
}

void runChute(const Chute& chute, DemEngine& e, const ChuteRunSpec& spec, ChuteRunProgress& p, const ProgressHook& hook,
              const ChuteSampleHook& onSample) {
  const double dt = e.settings().dt;
  auto sample = [&] {
    p.t.push_back(e.time());
    p.ke.push_back(kePerParticle(e, chute));
    p.u.push_back(meanVelocity(chute, e));
    p.h.push_back(layerThickness(chute, e));
    p.phaseOf.push_back(static_cast<double>(p.phase));
  };
  auto after = [&] {
    if (onSample) onSample(e, p);
  };
  auto enter = [&](ChutePhase next) {
    p.phase = next;
    p.stepInPhase = 0;
    e.setGravity(chuteGravity(spec, next));
  };
  if (p.phase == ChutePhase::Pluviation) {
    // A run saved on the sample that found the bed at rest does not rain on.
    if (p.quiet < kRestChecks)
      runPhaseFrom(chute, e, p.stepInPhase, spec.settleMaxTau, phaseSteps(kRestCheckTau, dt), chutePhaseName(ChutePhase::Pluviation), hook, [&] {
        sample();
        return !restTest(p.quiet, p.ke.back());
      }, after);
    p.settledH = p.h.empty() ? layerThickness(chute, e) : p.h.back();
    enter(spec.accelerateTau > 0.0 ? ChutePhase::Acceleration : ChutePhase::Flow);
  }
  const long every = phaseSteps(spec.sampleIntervalTau, dt);
  if (p.phase == ChutePhase::Acceleration) {
    runPhaseFrom(chute, e, p.stepInPhase, spec.accelerateTau, every, chutePhaseName(ChutePhase::Acceleration), hook, [&] {
      sample();
      return true;
    }, after);
    enter(ChutePhase::Flow);
  }
  runPhaseFrom(chute, e, p.stepInPhase, spec.flowTau, every, chutePhaseName(ChutePhase::Flow), hook, [&] {
    sample();
    return true;
  }, after);
}

}  // namespace granflow::dem
