#pragma once
// The one phase runner of every chute protocol (granflow dem's sequence, the pluviation, the
// h_stop trials, the steady phases): a phase of a given simulated length run in chunks, with a
// sample after each chunk. Internal to dem/.
#include <algorithm>
#include <cmath>
#include <string>

#include "granflow/dem/Chute.hpp"
#include "granflow/dem/ChuteProtocols.hpp"
#include "granflow/dem/DemEngine.hpp"

namespace granflow::dem {

/// Whole steps in a phase of `tau` (rounded), at least one: a phase that is run has a length.
/// (Optional intervals, where 0 means "never", are the apps' stepsFor.)
inline long phaseSteps(double tau, double dt) { return std::max(1L, static_cast<long>(std::llround(tau / dt))); }

inline double kePerParticle(const DemEngine& e, const Chute& c) {
  return e.kineticEnergy() / static_cast<double>(std::max<std::size_t>(1, c.flowing()));
}

/// The rest test (kRestKePerParticle, kRestChecks; checked every kRestCheckTau): counts the
/// consecutive quiet checks in `quiet`; true once the bed is at rest.
inline bool restTest(int& quiet, double kePerParticleNow) {
  quiet = kePerParticleNow < kRestKePerParticle ? quiet + 1 : 0;
  return quiet >= kRestChecks;
}

/// Runs a phase `tau` long on from stepInPhase in chunks of `every` steps; after each chunk the
/// progress hook, then `each` (it samples; return false to end the phase), then `after` (e.g.
/// the protocol's sample hook, which may checkpoint what `each` recorded).
template <class Each, class After>
void runPhaseFrom(const Chute& chute, DemEngine& e, long& stepInPhase, double tau, long every, const std::string& phase,
                  const ProgressHook& hook, Each each, After after) {
  const long total = phaseSteps(tau, e.settings().dt);
  while (stepInPhase < total) {
    const long n = std::min(every, total - stepInPhase);
    e.run(n);
    stepInPhase += n;
    if (hook)
      hook(PhaseReport{phase, static_cast<double>(stepInPhase) * e.settings().dt, tau, meanVelocity(chute, e), layerThickness(chute, e),
                       kePerParticle(e, chute)});
    const bool more = each();
    after();
    if (!more) return;
  }
}

/// Runs `tau` in chunks of `every` steps, calling `each` after every chunk (return false to stop).
template <class F>
void runFor(const Chute& chute, DemEngine& e, double tau, long every, const std::string& phase, const ProgressHook& hook, F each) {
  long k = 0;
  runPhaseFrom(chute, e, k, tau, every, phase, hook, each, [] {});
}

}  // namespace granflow::dem
