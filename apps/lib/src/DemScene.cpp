#include "granflow/app/DemScene.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace granflow::app {
namespace {

constexpr double kMaxStepsPerContact = 2000.0;

// A protocol window: the scene's value, else the preset's (FidelityPresets.hpp).
double window(const Scene& scene, const char* section, const char* key) {
  if (scene.has(section, key)) return scene.real(section, key);
  return presetDefault(fidelityPreset(demPreset(scene)), section, key);
}

}  // namespace

std::string particleLabel(const dem::Chute& chute) {
  if (!chute.bodies) return "spheres";
  std::ostringstream s;
  s << "rods (AR " << chute.shape.aspectRatio << ", " << chute.shape.spheres << " spheres each, l_a = " << chute.shape.length << " d)";
  return s.str();
}

std::string demPreset(const Scene& scene) { return scene.text("contact", "preset"); }

dem::ChuteSpec chuteSpecFromScene(const Scene& scene) {
  dem::ChuteSpec spec;
  spec.L = scene.real("chute", "length_d");
  spec.W = scene.real("chute", "width_d");
  spec.H = scene.real("chute", "thickness_d");
  spec.dMin = scene.real("chute", "diameter_min");
  spec.dMax = scene.real("chute", "diameter_max");
  spec.packingFraction = scene.real("chute", "packing_fraction");
  spec.seed = static_cast<unsigned long long>(scene.integer("chute", "seed"));
  if (spec.dMax < spec.dMin) scene.fail("chute", "diameter_max", "must be >= diameter_min");
  spec.aspectRatio = scene.real("chute", "ar");
  if (const long long P = scene.integer("chute", "spheres_per_rod"); P > 0) {
    if (spec.aspectRatio == 1.0) scene.fail("chute", "spheres_per_rod", "applies to rods only (ar > 1)");
    spec.spheresPerRod = static_cast<int>(P);
    try {
      (void)dem::makeRodShape(spec.aspectRatio, spec.spheresPerRod);
    } catch (const std::invalid_argument& e) {
      scene.fail("chute", "spheres_per_rod", e.what());
    }
  }
  return spec;
}

dem::ChuteRunSpec chuteRunSpecFromScene(const Scene& scene) {
  dem::ChuteRunSpec spec;
  spec.settleMaxTau = scene.real("chute", "settle_max_tau");
  spec.accelerateAngleDeg = scene.real("chute", "accelerate_angle_deg");
  spec.accelerateTau = scene.flag("chute", "accelerate") ? scene.real("chute", "accelerate_time_tau") : 0.0;
  spec.thetaDeg = scene.real("chute", "theta_deg");
  spec.flowTau = scene.real("chute", "t_end_tau");
  spec.sampleIntervalTau = scene.real("chute", "sample_interval_tau");
  return spec;
}

dem::DemSettings demSettingsFromScene(const Scene& scene) {
  dem::DemSettings s = presetSettings(fidelityPreset(demPreset(scene)));
  if (scene.has("contact", "kn")) s.contact.kn = scene.real("contact", "kn");
  s.contact.kt = s.contact.kn * scene.real("contact", "kt_over_kn");
  s.contact.restitution = scene.real("contact", "restitution");
  s.contact.mu = scene.real("contact", "mu");
  s.contact.ct = scene.real("contact", "ct");
  s.contact.damping = scene.text("contact", "damping") == "gamma" ? dem::DampingForm::FixedGamma : dem::DampingForm::Restitution;
  s.contact.gammaN = scene.real("contact", "gamma_n");
  if (scene.has("contact", "dt_tau")) s.dt = scene.real("contact", "dt_tau");
  return s;
}

dem::DemSettings checkedSettings(const Scene& scene, const dem::Chute& chute) {
  dem::DemSettings s = demSettingsFromScene(scene);
  s.box = chute.box;
  double tc = 0.0;
  try {
    const auto probe = dem::startEngine(chute.particles, chute.bodies, s);  // checks dt against the lightest pair
    tc = probe->lightestContactTime();
  } catch (const dem::DemError& e) {
    scene.fail("contact", "dt_tau", e.what());
  }
  // A step far below the contact time resolves nothing more and only costs: the paper resolves
  // t_c with 41.7 steps; below t_c/2000 (48 times its steps) a run would take days.
  if (s.dt < tc / kMaxStepsPerContact) {
    std::ostringstream m;
    m << s.dt << " tau is below t_c/" << kMaxStepsPerContact << " = " << tc / kMaxStepsPerContact << " tau (t_c = " << tc
      << " tau, the lightest pair's contact time; the paper resolves it with 41.7 steps), so every tau would cost "
      << 1.0 / s.dt << " steps; allowed: [" << tc / kMaxStepsPerContact << ", " << tc / 20.0 << "] tau";
    scene.fail("contact", "dt_tau", m.str());
  }
  return s;
}

dem::HstopSpec hstopSpecFromScene(const Scene& scene) {
  dem::HstopSpec h;
  h.accelerateAngleDeg = scene.real("chute", "accelerate_angle_deg");
  h.accelerateTau = scene.flag("chute", "accelerate") ? window(scene, "hstop", "accelerate_tau") : 0.0;
  h.thetaLowDeg = scene.real("hstop", "theta_low_deg");
  h.thetaHighDeg = scene.real("hstop", "theta_high_deg");
  if (h.thetaHighDeg <= h.thetaLowDeg) scene.fail("hstop", "theta_high_deg", "must be above theta_low_deg");
  h.resolutionDeg = scene.real("hstop", "resolution_deg");
  h.observeTau = window(scene, "hstop", "observe_tau");
  h.windowTau = window(scene, "hstop", "window_tau");
  if (h.windowTau > h.observeTau) scene.fail("hstop", "window_tau", "must not exceed observe_tau");
  h.stoppedU = scene.real("hstop", "stopped_u");
  h.creepFroude = window(scene, "hstop", "creep_froude");
  h.decelerationTolerance = scene.real("hstop", "deceleration_tolerance");
  return h;
}

dem::SteadySpec steadySpecFromScene(const Scene& scene) {
  dem::SteadySpec s;
  s.thetaDeg = scene.real("chute", "theta_deg");
  s.accelerate = scene.flag("steady", "accelerate");
  s.accelerateAngleDeg = scene.real("chute", "accelerate_angle_deg");
  s.accelerateTau = scene.real("chute", "accelerate_time_tau");
  s.maxTau = window(scene, "steady", "max_tau");
  s.trendWindowTau = window(scene, "steady", "trend_window_tau");
  s.tolerance = window(scene, "steady", "tolerance");
  s.averageTau = window(scene, "steady", "average_tau");
  s.stoppedU = scene.real("steady", "stopped_u");
  // At least 64 samples in the averaging window, so the block-averaged errors have levels to plateau on.
  s.sampleIntervalTau = std::min(scene.real("chute", "sample_interval_tau"), s.averageTau / 64.0);
  if (s.trendWindowTau > s.maxTau) scene.fail("steady", "trend_window_tau", "must not exceed max_tau");
  s.observation.layerD = scene.real("observables", "layer_d");
  s.observation.excludeD = scene.real("observables", "exclude_d");
  s.observation.intervalTau = scene.real("observables", "interval_tau");
  if (scene.flag("observables", "profiles")) s.profiles = s.observation;
  s.orientation = scene.flag("observables", "orientation");
  if (s.orientation && scene.real("chute", "ar") <= 1.0)
    scene.fail("observables", "orientation", "needs rods ([chute] ar > 1): spheres have no orientation");
  return s;
}

}  // namespace granflow::app
