#include "granflow/app/FidelityPresets.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace granflow::app {
namespace {

constexpr double kPaperKn = 7.5e5, kPaperDt = 6.26e-5;

// The preset's dt keeps t_c / dt of the paper at its stiffness (t_c scales as 1/sqrt(k_n)).
double scaledDt(double kn) { return kPaperDt * std::sqrt(kPaperKn / kn); }

// The protocol windows of paper and fast. h_stop: 50 tau windows watched up to 1000 tau and a
// creep test at Fr 0.1 (docs/validation/hstop_protocol: with 10 tau windows a layer decaying
// over a hundred tau passed as flowing, and a layer creeping at Fr 0.03-0.13 did with 50 tau).
std::vector<PresetDefault> physicsWindows(double steadyMaxTau, double trendTau, double averageTau) {
  return {{"hstop", "accelerate_tau", 16.0},      {"hstop", "observe_tau", 1000.0},        {"hstop", "window_tau", 50.0},
          {"hstop", "creep_froude", 0.1},         {"steady", "max_tau", steadyMaxTau},     {"steady", "trend_window_tau", trendTau},
          {"steady", "tolerance", 0.02},          {"steady", "average_tau", averageTau}};
}

// 7.5e5, 1.21e-4: three significant digits, exponent without padding.
std::string compact(double x) {
  const int e = static_cast<int>(std::floor(std::log10(std::fabs(x))));
  std::ostringstream m;
  m.precision(3);
  m << x / std::pow(10.0, e);
  return e == 0 ? m.str() : m.str() + "e" + std::to_string(e);
}

}  // namespace

const std::vector<FidelityPreset>& fidelityPresets() {
  // Rates measured here on one core of the 2-vCPU machine with the other core busy: granflow's
  // AR 1 steady run at H = 9.3 d (1.9e7), rods at the paper's stiffness (1.8e7: the AR 1.5 paper
  // box at 1.8-2.0e7 by `granflow bench dem --from`, AR 3 at 2.4e7 by `--part rods`, 2026-12-24),
  // the smoke campaign (1.08e7 spheres, 6.1e6 rods of AR 1.5).
  static const std::vector<FidelityPreset> presets = {
      {"paper", kPaperKn, kPaperDt, "the paper's contact law; for calibration", physicsWindows(1000.0, 150.0, 200.0), 1.9e7, 1.8e7},
      {"fast", 2e5, scaledDt(2e5), "Silbert et al. (2001)'s stiffness; biased for rods (+14 % in u at AR 1.5), not for calibrating them",
       physicsWindows(600.0, 100.0, 100.0), 1.9e7, 1.8e7},
      {"smoke", 2e4, scaledDt(2e4), "short windows, seconds: for tests and for checking a scene, not physics",
       {{"hstop", "accelerate_tau", 1.0},
        {"hstop", "observe_tau", 10.0},
        {"hstop", "window_tau", 1.0},
        {"hstop", "creep_froude", 0.0},
        {"steady", "max_tau", 12.0},
        {"steady", "trend_window_tau", 3.0},
        {"steady", "tolerance", 0.2},
        {"steady", "average_tau", 3.0}},
       1.1e7, 6.0e6}};
  return presets;
}

const FidelityPreset& fidelityPreset(std::string_view name) {
  for (const auto& p : fidelityPresets())
    if (p.name == name) return p;
  throw std::invalid_argument("no fidelity preset '" + std::string(name) + "'");
}

double presetDefault(const FidelityPreset& preset, std::string_view section, std::string_view key) {
  for (const auto& d : preset.defaults)
    if (d.section == section && d.key == key) return d.value;
  throw std::invalid_argument("preset " + std::string(preset.name) + " has no default for [" + std::string(section) + "] " + std::string(key));
}

double referenceRate(bool rods, std::string_view preset) {
  const FidelityPreset& p = fidelityPreset(preset);
  return rods ? p.rodRate : p.sphereRate;
}

dem::DemSettings presetSettings(const FidelityPreset& preset) {
  dem::DemSettings s;
  s.contact.kn = s.contact.kt = preset.kn;
  s.dt = preset.dt;
  s.lossBelowZ = -1.6;  // below the base spheres' centres
  s.renumberSpheres = true;  // threads' ranges stay layers of the flow (outputs follow DemEngine::origin)
  return s;
}

std::string presetDefaultsText(std::string_view section) {
  std::ostringstream t;
  const char* sep = "";
  for (const auto& p : fidelityPresets()) {
    t << sep << p.name << ":";
    const char* comma = " ";
    for (const auto& d : p.defaults)
      if (d.section == section) {
        t << comma << d.key << " " << d.value;
        comma = ", ";
      }
    sep = "; ";
  }
  return t.str();
}

std::string presetContactText() {
  std::ostringstream t;
  const char* sep = "";
  for (const auto& p : fidelityPresets()) {
    t << sep << "\"" << p.name << "\": k_n = k_t = " << compact(p.kn) << ", dt = " << compact(p.dt) << " tau (" << p.purpose << ")";
    sep = "; ";
  }
  return t.str();
}

}  // namespace granflow::app
