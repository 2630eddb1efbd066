#include "granflow/app/RunCost.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "granflow/app/DemScene.hpp"
#include "granflow/app/InputError.hpp"
#include "granflow/app/RunoutScenario.hpp"
#include "granflow/dem/Chute.hpp"

namespace granflow::app {
namespace {

// Cost model: a run's expected length in tau, from the protocol's windows (fitted to the smoke
// campaign and to granflow's AR 1 paper-preset runs, README > Campaigns):
//  - pluviation until at rest: about 12 + H tau (15-22 tau measured at H = 3-9 d),
//  - an h_stop trial: the acceleration, then the decision after max(2 windows, 0.2 observe_tau)
//    (7 tau at smoke size; with the paper's 50 tau windows and the creep test, 116-175 tau for
//    trials within 1 deg of theta_stop at AR 1, H = 9.25 d, docs/validation/hstop_protocol),
//  - the approach to steady state: the trend window and a quarter of the rest of max_tau
//    (4-6 tau at smoke size; 406 tau at AR 1, 25 deg, H = 19 d), less from a warm start.
double settleTau(double H, double settleMax) { return std::min(settleMax, 12.0 + H); }
constexpr double kDecideFraction = 0.2;
constexpr double kApproachFraction = 0.25;
constexpr double kWarmApproachFraction = 0.15;

std::string sci(double v) {
  std::ostringstream s;
  s.precision(2);
  s << v;
  return s.str();
}

}  // namespace

DemCost estimateDemCost(const Scene& scene, DemProtocol protocol, bool warm) {
  DemCost c;
  const dem::ChuteSpec spec = chuteSpecFromScene(scene);
  const dem::ChuteSize size = dem::chuteSize(spec);
  if (const double all = static_cast<double>(size.spheres + size.base); all > kMaxSpheres) {
    std::ostringstream m;
    m << "this chute would hold " << sci(all) << " spheres (L x W x H = " << spec.L << " x " << spec.W << " x "
      << spec.H << "); at about 1 kB each (0.72 kB measured for 3.5e5 spheres in the rain, more once dense) granflow takes at most " << sci(kMaxSpheres)
      << " spheres: make length_d, width_d or thickness_d smaller";
    // Name the key furthest above its default (20, 5, 20).
    const double l = spec.L / 20.0, w = spec.W / 5.0, h = spec.H / 20.0;
    scene.fail("chute", l >= w && l >= h ? "length_d" : w >= h ? "width_d" : "thickness_d", m.str());
  }
  c.bodies = size.flowing;
  c.spheres = size.spheres;
  c.rods = spec.aspectRatio > 1.0;
  c.dt = demSettingsFromScene(scene).dt;
  c.rate = referenceRate(c.rods, demPreset(scene));
  const double H = spec.H, settleMax = scene.real("chute", "settle_max_tau");
  if (protocol == DemProtocol::Run) {
    const double accel = scene.flag("chute", "accelerate") ? scene.real("chute", "accelerate_time_tau") : 0.0;
    const double run = accel + scene.real("chute", "t_end_tau");
    c.estimatedSteps = (settleTau(H, settleMax) + run) / c.dt;
    c.maximumSteps = (settleMax + run) / c.dt;
  } else if (protocol == DemProtocol::Hstop) {
    const dem::HstopSpec h = hstopSpecFromScene(scene);
    const double trials = 2.0 + std::max(0.0, std::ceil(std::log2((h.thetaHighDeg - h.thetaLowDeg) / h.resolutionDeg)));
    const double decide = std::min(h.observeTau, std::max(2.0 * h.windowTau, kDecideFraction * h.observeTau));
    c.estimatedSteps = (settleTau(H, settleMax) + trials * (h.accelerateTau + decide)) / c.dt;
    c.maximumSteps = (settleMax + trials * (h.accelerateTau + h.observeTau)) / c.dt;
  } else {
    const dem::SteadySpec st = steadySpecFromScene(scene);
    const double accel = st.accelerate ? st.accelerateTau : 0.0;
    const double approach = st.trendWindowTau + (warm ? kWarmApproachFraction : kApproachFraction) * (st.maxTau - st.trendWindowTau);
    c.estimatedSteps = ((warm ? 0.0 : settleTau(H, settleMax)) + accel + approach + st.averageTau) / c.dt;
    c.maximumSteps = ((warm ? 0.0 : settleMax) + accel + st.maxTau + st.averageTau) / c.dt;
  }
  return c;
}

void refuseImpossibleCost(const Scene& scene, DemProtocol protocol, const DemCost& cost) {
  const double hours = cost.cpuHours(cost.estimatedSteps);
  if (hours <= kMaxCpuHours) return;
  std::ostringstream m;
  m << "the run would take about " << sci(hours) << " CPU-hours (" << sci(static_cast<double>(cost.spheres)) << " spheres x "
    << sci(cost.estimatedSteps) << " steps at " << sci(cost.rate) << " sphere-steps/s); granflow refuses a run of more than "
    << sci(kMaxCpuHours) << " CPU-hours";
  // Name the key that sets the length of this protocol.
  if (protocol == DemProtocol::Run) scene.fail("chute", "t_end_tau", m.str() + ": shorten t_end_tau or the chute");
  if (protocol == DemProtocol::Hstop) scene.fail("hstop", "observe_tau", m.str() + ": shorten observe_tau or widen resolution_deg");
  scene.fail("steady", "max_tau", m.str() + ": shorten max_tau or average_tau");
}

std::string costLine(const DemCost& cost, const std::string& preset) {
  std::ostringstream s;
  s.precision(3);
  s << "estimated cost: " << cost.spheres << " spheres x " << sci(cost.estimatedSteps) << " steps = "
    << sci(cost.estimatedSteps * static_cast<double>(cost.spheres)) << " sphere-steps, about " << cost.cpuHours(cost.estimatedSteps)
    << " CPU-h at the " << preset << " preset's " << sci(cost.rate) << " sphere-steps/s per thread (at most "
    << cost.cpuHours(cost.maximumSteps) << " CPU-h)";
  return s.str();
}

RunoutCost estimateRunoutCost(const Scene& scene, const RunoutScenario& sc) {
  RunoutCost c;
  c.cells = sc.mesh.cells;
  const double tEnd = sc.run.endTime;
  c.snapshotValues = 2.0 * c.cells * (std::floor(tEnd / sc.run.outputInterval) + 2.0);
  if (c.snapshotValues > kMaxSnapshotValues) {
    std::ostringstream m;
    m << sc.run.outputInterval << " s would keep " << sci(c.snapshotValues / c.cells / 2.0) << " snapshots of " << c.cells
      << " cells to t_end_s (" << sci(c.snapshotValues * 8.0 / 1e9) << " GB); allowed: output_interval_s >= "
      << sci(2.0 * c.cells * tEnd / kMaxSnapshotValues) << " s at these cells and t_end_s";
    scene.fail("run", "output_interval_s", m.str());
  }
  // The fastest the mass can move: free fall down the whole drop of the bed, plus the wave speed.
  double zMax = -1e300, zMin = 1e300;
  for (int i = 0; i < sc.mesh.cells; ++i) {
    const double z = sc.topography->elevation(sc.mesh.center(i));
    zMax = std::max(zMax, z);
    zMin = std::min(zMin, z);
  }
  const double g = sc.model.gravity;
  const double speed = std::sqrt(2.0 * g * std::max(zMax - zMin, 0.0)) + std::sqrt(g * sc.release.maxDepth());
  const double dt = std::min(sc.time.maxStep, sc.time.cfl * sc.mesh.ds / std::max(speed, 1e-300));
  c.steps = tEnd / dt;
  if (c.cells * c.steps > kMaxRunoutCellSteps) {
    std::ostringstream m;
    m << c.cells << " cells would take up to " << sci(c.steps) << " steps of " << sci(dt) << " s to t_end_s = " << tEnd
      << " s (" << sci(c.cells * c.steps) << " cell-steps, about " << sci(c.seconds() / 86400.0)
      << " days); allowed: at most " << sci(kMaxRunoutCellSteps) << " cell-steps, so cells <= "
      << sci(std::sqrt(kMaxRunoutCellSteps / (c.steps / c.cells))) << " at this t_end_s";
    scene.fail("numerics", "cells", m.str());
  }
  return c;
}

std::string costLine(const RunoutCost& cost) {
  std::ostringstream s;
  s.precision(3);
  s << "estimated cost: " << cost.cells << " cells x up to " << sci(cost.steps) << " steps = " << sci(cost.cells * cost.steps)
    << " cell-steps if it runs to t_end_s, at most about ";
  if (cost.seconds() < 7200.0) s << cost.seconds() / 60.0 << " min";
  else s << cost.seconds() / 3600.0 << " h";
  s << " on one core (most runs stop at rest sooner)";
  return s.str();
}

}  // namespace granflow::app
