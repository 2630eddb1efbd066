#include "granflow/app/CampaignPlan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "granflow/app/DemScene.hpp"
#include "granflow/app/HstopRun.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/RunCost.hpp"
#include "granflow/app/SteadyRun.hpp"

namespace granflow::app {
namespace {

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string fixed2(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}


}  // namespace

const std::vector<std::string>& campaignSections() {
  static const std::vector<std::string> s = {"chute", "contact", "hstop", "steady", "observables", "campaign", "campaign.ar", "output"};
  return s;
}

const CampaignRun* CampaignPlan::find(const std::string& id) const {
  for (const auto& r : runs)
    if (r.id == id) return &r;
  return nullptr;
}

std::filesystem::path runDir(const CampaignPlan& plan, const CampaignRun& run) { return plan.dir / "runs" / run.id; }

Scene runScene(const CampaignPlan& plan, const CampaignRun& run) {
  std::vector<std::string> o = plan.overrides;
  o.insert(o.end(), run.overrides.begin(), run.overrides.end());
  // The campaign scene holds both protocols' sections and its own: each run reads its protocol's.
  return Scene::load(plan.sceneFile, run.kind == RunKind::Hstop ? hstopSections() : steadySections(), o, campaignSections());
}

CampaignPlan planCampaign(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const Scene scene = Scene::load(file, campaignSections(), overrides);
  CampaignPlan plan;
  plan.sceneFile = file;
  plan.overrides = overrides;
  plan.dir = scene.text("output", "dir");
  if (plan.dir.empty()) scene.fail("output", "dir", "must name a directory");
  plan.threadsPerRun = static_cast<int>(scene.integer("campaign", "threads_per_run"));
  plan.fit = scene.flag("campaign", "fit");
  plan.fitGamma = scene.flag("campaign", "fit_gamma");
  plan.warmStart = scene.flag("campaign", "warm_start");
  plan.figures = scene.flag("output", "figures");
  plan.rate = scene.optionalReal("campaign", "rate_sphere_steps_per_s");
  plan.resolvedToml = scene.resolvedToml();
  plan.preset = demPreset(scene);
  const long long replicas = scene.integer("campaign", "replicas");
  const long long seed0 = scene.integer("chute", "seed");
  const std::size_t entries = scene.count("campaign.ar");
  if (entries == 0)
    throw InputError((file.empty() ? std::string("scene") : file.string()) +
                     ": a campaign needs at least one [[campaign.ar]] entry (docs/scene-keys.md)");

  std::set<double> ars;
  for (std::size_t e = 0; e < entries; ++e) {
    const std::string sec = Scene::element("campaign.ar", e);
    const double ar = scene.real(sec, "ar");
    if (!ars.insert(ar).second) scene.fail(sec, "ar", "AR " + number(ar) + " has two [[campaign.ar]] entries; merge them");
    const std::vector<double>& hstopH = scene.reals(sec, "hstop_thickness_d");
    const std::vector<double>& theta = scene.reals(sec, "steady_theta_deg");
    const std::vector<double>& steadyH = scene.reals(sec, "steady_thickness_d");
    for (double h : hstopH) if (!(h > 0.0)) scene.fail(sec, "hstop_thickness_d", "thicknesses must be > 0 d");
    for (double h : steadyH) if (!(h > 0.0)) scene.fail(sec, "steady_thickness_d", "thicknesses must be > 0 d");
    for (double t : theta) if (!(t > 0.0)) scene.fail(sec, "steady_theta_deg", "angles must be > 0 deg");
    if (theta.empty() != steadyH.empty())
      scene.fail(sec, theta.empty() ? "steady_theta_deg" : "steady_thickness_d",
                 "steady runs need both steady_theta_deg and steady_thickness_d (a grid of theta x H)");
    if (hstopH.empty() && theta.empty()) scene.fail(sec, "ar", "this entry names no runs (hstop_thickness_d, steady_*)");
    const auto low = scene.optionalReal(sec, "hstop_theta_low_deg").value_or(scene.real("hstop", "theta_low_deg"));
    const auto high = scene.optionalReal(sec, "hstop_theta_high_deg").value_or(scene.real("hstop", "theta_high_deg"));
    if (!hstopH.empty() && high <= low)
      scene.fail(sec, scene.has(sec, "hstop_theta_high_deg") ? "hstop_theta_high_deg" : "hstop_theta_low_deg",
                 "the bracket's high end (" + number(high) + " deg) must be above its low end (" + number(low) + " deg)");
    if (plan.fit) {
      std::set<double> distinct(hstopH.begin(), hstopH.end());
      if (distinct.size() < 4)
        scene.fail(sec, "hstop_thickness_d", "the fit of Eq. 1 needs h_stop at >= 4 distinct H per AR (or [campaign] fit = false)");
      const std::size_t need = plan.fitGamma ? 4 : 3;
      if (theta.size() * steadyH.size() < need)
        scene.fail(sec, "steady_theta_deg", "the fit of Eq. 2 needs >= " + std::to_string(need) +
                                                " steady (theta, H) points per AR (or [campaign] fit = false)");
    }
    const std::string arText = fixed2(ar);
    // h_stop runs: a thickness listed k times gets seeds seed, seed + 1, ...
    std::map<double, long long> seen;
    for (double h : hstopH) {
      CampaignRun r;
      r.kind = RunKind::Hstop;
      r.ar = ar;
      r.H = h;
      r.seed = seed0 + seen[h]++;
      r.id = "hstop_ar" + arText + "_H" + fixed2(h) + "_seed" + std::to_string(r.seed);
      r.overrides = {"chute.ar=" + number(ar), "chute.thickness_d=" + number(h), "chute.seed=" + std::to_string(r.seed),
                     "hstop.theta_low_deg=" + number(low), "hstop.theta_high_deg=" + number(high)};
      plan.runs.push_back(std::move(r));
    }
    // Steady runs: theta x H x replicas; a warm-start chain per (H, seed) in descending theta.
    std::vector<double> thetaDown = theta;
    std::sort(thetaDown.begin(), thetaDown.end(), std::greater<>());
    for (double h : steadyH)
      for (long long k = 0; k < replicas; ++k) {
        std::string previous;
        for (double t : thetaDown) {
          CampaignRun r;
          r.kind = RunKind::Steady;
          r.ar = ar;
          r.H = h;
          r.thetaDeg = t;
          r.seed = seed0 + k;
          r.id = "steady_ar" + arText + "_theta" + fixed2(t) + "_H" + fixed2(h) + "_seed" + std::to_string(r.seed);
          r.overrides = {"chute.ar=" + number(ar), "chute.thickness_d=" + number(h), "chute.seed=" + std::to_string(r.seed),
                         "chute.theta_deg=" + number(t)};
          if (plan.warmStart) r.parent = previous;
          // A warm-started run is another run than the cold one of the same scene (its id says so,
          // so neither is ever imported as the other).
          if (!r.parent.empty()) r.id += "_warm";
          previous = r.id;
          plan.runs.push_back(std::move(r));
        }
      }
  }
  // Ids name directories: two runs must never share one.
  std::set<std::string> ids;
  for (auto& r : plan.runs) {
    if (!ids.insert(r.id).second)
      throw InputError((file.empty() ? std::string("scene") : file.string()) + ": two runs of the plan are both " + r.id +
                       " (angles and thicknesses are named to 0.01; a repeated value in steady_theta_deg or steady_thickness_d?)");
    r.overrides.push_back("output.dir=" + (runDir(plan, r)).string());
  }

  // Particle counts and the cost model (RunCost.hpp).
  for (auto& r : plan.runs) {
    const Scene s = runScene(plan, r);
    const DemCost cost = estimateDemCost(s, r.kind == RunKind::Hstop ? DemProtocol::Hstop : DemProtocol::Steady, !r.parent.empty());
    r.particles = cost.bodies;
    r.spheres = cost.spheres;
    r.rods = cost.rods;
    r.dt = cost.dt;
    r.estimatedSteps = cost.estimatedSteps;
    r.maximumSteps = cost.maximumSteps;
  }
  return plan;
}

}  // namespace granflow::app
