#include "granflow/shallow/RunoutSimulation.hpp"

#include <algorithm>
#include <cmath>

#include "granflow/shallow/ShallowError.hpp"

namespace granflow::shallow {

RunoutRecord runRunout(TimeIntegrator& integ, const RunoutOptions& o,
                       const std::function<void(double, const FlowDiagnostics&)>& progress) {
  if (!(o.endTime > integ.time())) throw ShallowError("runout: end time must lie after the start");
  if (!(o.outputInterval > 0.0)) throw ShallowError("runout: output interval must be > 0");
  const ShallowModel& model = integ.model();
  const Mesh& mesh = model.mesh();
  const int n = mesh.cells;
  RunoutRecord r;
  r.maxDepthEnvelope.assign(static_cast<std::size_t>(n), 0.0);
  r.maxSpeedEnvelope.assign(static_cast<std::size_t>(n), 0.0);
  r.arrivalTime.assign(o.stations.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<int> stationCell;
  for (double s : o.stations) {
    const int c = static_cast<int>(std::floor((s - mesh.s0) / mesh.ds));
    if (c < 0 || c >= n) throw ShallowError("runout: station at s = " + std::to_string(s) + " m lies outside the mesh");
    stationCell.push_back(c);
  }

  auto sampleSeries = [&](const FlowDiagnostics& d) {
    r.time.push_back(integ.time());
    r.front.push_back(d.front);
    r.rear.push_back(d.rear);
    r.volume.push_back(d.volume);
    r.outflow.push_back(d.outflow);
    r.kineticEnergy.push_back(d.kineticEnergy);
    r.maxSpeed.push_back(d.maxSpeed);
  };
  double outflowSeen = 0.0;
  auto observe = [&](const double* U, const FlowDiagnostics& d, bool sample) {
    const ConstStateView s(U, n);
    // Mass leaves only through an end whose outer cell holds some.
    if (d.outflow > outflowSeen + 1e-12 * std::max(1e-300, r.initial.volume)) {
      if (std::isnan(r.outflowStart)) r.outflowStart = integ.time();
      const bool down = s.h[n - 1] > 0.0, up = s.h[0] > 0.0;
      const std::string end = down && up ? "both" : down ? "downslope" : up ? "upslope" : r.outflowThrough;
      r.outflowThrough = r.outflowThrough.empty() || r.outflowThrough == end ? end : "both";
      outflowSeen = d.outflow;
    }
    for (int i = model.activeRange().begin; i < model.activeRange().end; ++i) {  // dry outside it
      const std::size_t k = static_cast<std::size_t>(i);
      r.maxDepthEnvelope[k] = std::max(r.maxDepthEnvelope[k], s.h[i]);
      r.maxSpeedEnvelope[k] = std::max(r.maxSpeedEnvelope[k], std::fabs(model.velocity(s.h[i], s.q[i])));
    }
    for (std::size_t k = 0; k < stationCell.size(); ++k)
      if (std::isnan(r.arrivalTime[k]) && s.h[stationCell[k]] > o.coveredDepth) r.arrivalTime[k] = integ.time();
    if (sample) sampleSeries(d);
  };
  auto snapshot = [&](const double* U) {
    if (!o.recordSnapshots) return;
    const ConstStateView s(U, n);
    r.snapshotTimes.push_back(integ.time());
    r.snapshotDepth.emplace_back(s.h, s.h + n);
    std::vector<double> u(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) u[static_cast<std::size_t>(i)] = model.velocity(s.h[i], s.q[i]);
    r.snapshotVelocity.push_back(std::move(u));
  };

  r.initial = diagnose(model, integ.state(), o.coveredDepth, o.edgeVolumeFraction);
  observe(integ.state(), r.initial, true);
  snapshot(integ.state());
  const double sampleInterval = o.outputInterval / 20.0;
  double nextSample = integ.time() + sampleInterval, nextSnapshot = integ.time() + o.outputInterval;
  double peakKE = r.initial.kineticEnergy;
  r.stopReason = "end time";
  FlowDiagnostics d = r.initial;
  while (integ.time() < o.endTime) {
    integ.step(std::min(o.endTime, nextSnapshot));
    d = diagnose(model, integ.state(), o.coveredDepth, o.edgeVolumeFraction);
    const bool sample = integ.time() >= nextSample - 1e-12;
    if (sample) nextSample = integ.time() + sampleInterval;
    observe(integ.state(), d, sample);
    if (integ.time() >= nextSnapshot - 1e-12) {
      snapshot(integ.state());
      nextSnapshot += o.outputInterval;
    }
    if (progress) progress(integ.time(), d);
    peakKE = std::max(peakKE, d.kineticEnergy);
    if (d.staticEquilibrium) { r.stopReason = "static equilibrium"; break; }
    if (o.stopKineticFraction > 0.0 && peakKE > 0.0 && d.kineticEnergy < o.stopKineticFraction * peakKE &&
        d.kineticEnergy < peakKE) {
      r.stopReason = "kinetic energy";
      break;
    }
  }
  if (r.time.empty() || r.time.back() != integ.time()) sampleSeries(d);
  if (o.recordSnapshots && r.snapshotTimes.back() != integ.time()) snapshot(integ.state());
  r.final = d;
  r.stopTime = integ.time();
  r.statistics = integ.statistics();
  r.peakKineticEnergy = peakKE;
  return r;
}

}  // namespace granflow::shallow

namespace granflow::shallow {

double runoutAngleDeg(double drop, double horizontal) {
  return horizontal > 0.0 ? std::atan2(drop, horizontal) * 180.0 / M_PI : 0.0;
}

RunoutSummary summarize(const Topography& topo, const Mesh& mesh, const RunoutRecord& r,
                        const std::vector<double>& h0, const std::vector<double>& h1) {
  RunoutSummary s;
  s.frontInitial = r.initial.front;
  s.frontFinal = r.final.front;
  s.runoutDistance = topo.horizontal(s.frontFinal) - topo.horizontal(s.frontInitial);
  s.depositLength = r.final.front - r.final.rear;
  s.maxThickness = r.final.maxDepth;
  // The centre of mass: horizontal position and elevation.
  auto com = [&](const std::vector<double>& h, bool elevation) {
    double m = 0.0, v = 0.0;
    for (int i = 0; i < mesh.cells; ++i) {
      const double c = mesh.center(i);
      m += h[static_cast<std::size_t>(i)] * (elevation ? topo.elevation(c) : topo.horizontal(c));
      v += h[static_cast<std::size_t>(i)];
    }
    return v > 0.0 ? m / v : 0.0;
  };
  s.comTravel = com(h1, false) - com(h0, false);
  s.travelAngleDeg = runoutAngleDeg(com(h0, true) - com(h1, true), s.comTravel);
  const double top = r.initial.rear;
  s.angleOfReachDeg = runoutAngleDeg(topo.elevation(top) - topo.elevation(s.frontFinal),
                                     topo.horizontal(s.frontFinal) - topo.horizontal(top));
  s.stopTime = r.stopTime;
  s.volumeError = (r.final.volume + r.final.outflow - r.initial.volume) / r.initial.volume;
  s.outflowFraction = r.initial.volume > 0.0 ? r.final.outflow / r.initial.volume : 0.0;
  // Any mass out (beyond round-off) takes the front with it: the runout measured on the mesh is a lower bound.
  s.lowerBound = s.outflowFraction > 1e-9;
  s.atRest = r.stopReason != "end time";
  s.finalMaxSpeed = r.final.maxSpeed;
  s.finalKineticFraction = r.peakKineticEnergy > 0.0 ? r.final.kineticEnergy / r.peakKineticEnergy : 0.0;
  return s;
}

}  // namespace granflow::shallow
