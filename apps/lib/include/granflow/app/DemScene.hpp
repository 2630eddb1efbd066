#pragma once
// The DEM parts of a scene, read once for `granflow dem`, `hstop` and `steady`: the chute
// geometry ([chute]), the contact law and fidelity preset ([contact]), and the protocol
// windows whose defaults depend on the preset ([hstop], [steady], [observables]).
// The fidelity presets ([contact] preset) and their defaults: FidelityPresets.hpp.
#include <cmath>
#include <string>

#include "granflow/app/FidelityPresets.hpp"
#include "granflow/app/Scene.hpp"
#include "granflow/dem/Chute.hpp"
#include "granflow/dem/ChuteProtocols.hpp"
#include "granflow/dem/ChuteRun.hpp"
#include "granflow/dem/DemEngine.hpp"

namespace granflow::app {

/// Whole DEM steps in an optional interval of `tau` (rounded; 0 stays 0: "never"). The
/// protocols' phases, which always have a length, use dem's phaseSteps instead.
inline long intervalSteps(double tau, double dt) { return static_cast<long>(std::llround(tau / dt)); }
/// Every `every` steps counted from step 0: due when a multiple was crossed (never for every <= 0).
inline bool due(long stepsBefore, long stepsAfter, long every) { return every > 0 && stepsAfter / every > stepsBefore / every; }

dem::ChuteSpec chuteSpecFromScene(const Scene& scene);
/// `granflow dem`'s phases: settling, the acceleration (if [chute] accelerate), the flow at theta.
dem::ChuteRunSpec chuteRunSpecFromScene(const Scene& scene);
/// Contact law, dt and the loss check; box and gravity are set by the caller.
dem::DemSettings demSettingsFromScene(const Scene& scene);
/// "spheres", or "rods (AR 3, 5 spheres each)", for messages.
std::string particleLabel(const dem::Chute& chute);
/// The preset name ("paper", "fast", "smoke").
std::string demPreset(const Scene& scene);
dem::HstopSpec hstopSpecFromScene(const Scene& scene);
dem::SteadySpec steadySpecFromScene(const Scene& scene);

/// Builds the engine's settings for `chute` and checks dt against the contact time (a too large
/// dt is an InputError naming [contact] dt_tau and the safe value).
dem::DemSettings checkedSettings(const Scene& scene, const dem::Chute& chute);

}  // namespace granflow::app
