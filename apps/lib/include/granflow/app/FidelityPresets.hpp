#pragma once
// The fidelity presets ([contact] preset), in one table: each preset's contact stiffness and
// time step, the defaults of its protocol windows ([hstop], [steady]) and the engine rate the
// campaign planner assumes. The engine settings (DemScene), the protocol specs, the bench and the
// schema's text all read them from here.
//   paper  k_n = k_t = 7.5e5 m g/d, dt = 6.26e-5 tau (the paper's; docs/physics.md §2);
//   fast   k_n = k_t = 2e5 (Silbert et al. 2001), dt scaled to keep t_c/dt: 1.21e-4 tau;
//   smoke  k_n = k_t = 2e4, dt = 3.83e-4 tau and short windows: seconds, for tests and for
//          checking a scene; its numbers are not physics.
#include <string>
#include <string_view>
#include <vector>

#include "granflow/dem/DemEngine.hpp"

namespace granflow::app {

/// The default of one protocol key ([section] key) under a preset.
struct PresetDefault {
  std::string_view section, key;
  double value;
};

struct FidelityPreset {
  std::string_view name;
  double kn = 0.0;  ///< k_n = k_t, m g/d
  double dt = 0.0;  ///< tau; keeps the paper's t_c / dt (41.7 steps for two spheres of d)
  std::string_view purpose;
  std::vector<PresetDefault> defaults;
  /// Campaign planning: engine throughput on one thread (sphere-steps/s) for spheres and for rods.
  double sphereRate = 0.0, rodRate = 0.0;
};

/// paper, fast, smoke.
const std::vector<FidelityPreset>& fidelityPresets();
/// The preset of that name; std::invalid_argument for another (the scene's choice key refuses it first).
const FidelityPreset& fidelityPreset(std::string_view name);
/// The preset's default of [section] key; std::invalid_argument if the table has none.
double presetDefault(const FidelityPreset& preset, std::string_view section, std::string_view key);
/// Sphere-steps per second of one thread granflow assumes when nothing better is known (the
/// preset's planning rate for rods or for spheres; README > Campaigns).
double referenceRate(bool rods, std::string_view preset);
/// The contact law and dt of a preset alone (scene keys not applied).
dem::DemSettings presetSettings(const FidelityPreset& preset);
/// For the schema's text: "paper: observe_tau 1000, window_tau 50; fast: ...; smoke: ..." over
/// the defaults of `section`.
std::string presetDefaultsText(std::string_view section);
/// For the schema's text: each preset's k_n and dt and what it is for.
std::string presetContactText();

}  // namespace granflow::app
