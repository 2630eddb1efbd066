#pragma once
// A campaign is a plan (docs/physics.md §7): every run - h_stop or steady, AR, theta, H, seed,
// threads per run, warm-start parent - fixed from the scene before anything runs, so a run's
// result depends only on its parameters, never on the schedule or the worker. Each run is the
// campaign scene's chute, contact and protocol sections with a few keys set ([chute] ar,
// thickness_d, seed, theta_deg; the bracket; [output] dir = <dir>/runs/<id>), so a run can also
// be rerun by hand from its runs/<id>/scene.toml. The cost model gives each run its estimated
// sphere-steps; a rate turns them into CPU-hours.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "granflow/app/Scene.hpp"

namespace granflow::app {

enum class RunKind { Hstop, Steady };

struct CampaignRun {
  std::string id;  ///< e.g. steady_ar1.50_theta30.00_H20.00_seed1, "_warm" appended when it has a parent (its directory name)
  RunKind kind = RunKind::Steady;
  double ar = 1.0, thetaDeg = 0.0, H = 0.0;  ///< theta: steady runs only; H the target thickness (d)
  long long seed = 1;
  std::string parent;  ///< the run whose final state it starts from ("" : a fresh pluviation)
  std::vector<std::string> overrides;  ///< --set values that make its scene from the campaign scene
  std::size_t particles = 0;  ///< flowing spheres or rods
  std::size_t spheres = 0;    ///< moving spheres (a rod's sub-spheres counted)
  bool rods = false;
  double dt = 0.0;            ///< tau
  double estimatedSteps = 0.0, maximumSteps = 0.0;  ///< cost model: expected and at most
};

struct CampaignPlan {
  std::filesystem::path sceneFile;
  std::vector<std::string> overrides;  ///< the user's --set values
  std::filesystem::path dir;           ///< [output] dir
  int threadsPerRun = 1;
  bool fit = true, fitGamma = false, warmStart = false, figures = true;
  std::optional<double> rate;  ///< [campaign] rate_sphere_steps_per_s
  std::string preset;          ///< [contact] preset (the reference rate depends on it)
  std::string resolvedToml;    ///< the campaign scene, resolved
  std::vector<CampaignRun> runs;
  const CampaignRun* find(const std::string& id) const;
};

/// The sections a campaign scene reads.
const std::vector<std::string>& campaignSections();

/// Expands the scene into its runs (InputError naming the key for an empty or inconsistent
/// plan, a duplicate run, or too few points to fit an AR).
CampaignPlan planCampaign(const std::filesystem::path& scene, const std::vector<std::string>& overrides);

/// The scene of one run (sections of `granflow hstop` or `granflow steady`).
Scene runScene(const CampaignPlan& plan, const CampaignRun& run);
std::filesystem::path runDir(const CampaignPlan& plan, const CampaignRun& run);


}  // namespace granflow::app
