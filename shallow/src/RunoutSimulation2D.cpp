#include "granflow/shallow/RunoutSimulation2D.hpp"

#include <algorithm>
#include <cmath>

#include "granflow/shallow/ShallowError.hpp"

namespace granflow::shallow {

namespace {

// The diagnostics of one pass over the active cells, and (with peaks) the peak maps of the same
// pass: a run takes both at every step, from one sweep.
FlowDiagnostics2D sweep(const ShallowModel2D& model, const double* U, const RunoutPath& path, double threshold,
                        std::vector<double>* peakDepth, std::vector<double>* peakSpeed, std::vector<double>* arrival,
                        double t) {
  const Grid2D& g = model.grid();
  const double dA = g.dx * g.dy;
  FlowDiagnostics2D d;
  d.front = -std::numeric_limits<double>::infinity();
  bool empty = true;
  model.forEachCell(U, [&](const CellState& c) {
    if (!(c.H > 0.0)) return;
    d.volume += c.H * dA;
    d.kineticEnergy += 0.5 * c.H * c.speed * c.speed * dA;
    d.maxSpeed = std::max(d.maxSpeed, c.speed);
    if (peakDepth) {
      const std::size_t k = static_cast<std::size_t>(g.index(c.i, c.j));
      (*peakDepth)[k] = std::max((*peakDepth)[k], c.h);
      if (c.h > threshold) {
        (*peakSpeed)[k] = std::max((*peakSpeed)[k], c.speed);
        if (std::isnan((*arrival)[k])) (*arrival)[k] = t;
      }
    }
    if (c.h > threshold) {
      empty = false;
      d.wetArea += dA;
      d.front = std::max(d.front, path.along(g.xc(c.i), g.yc(c.j)));
    }
  });
  for (int k = 0; k < kBoundaries; ++k) d.outflow += U[model.outflowOffset() + k];
  if (empty) d.front = 0.0;
  return d;
}

}  // namespace

FlowDiagnostics2D diagnose2D(const ShallowModel2D& model, const double* U, const RunoutPath& path, double threshold) {
  return sweep(model, U, path, threshold, nullptr, nullptr, nullptr, 0.0);
}

RunoutRecord2D runRunout2D(ErkIntegrator2D& integ, const RunoutOptions& o, const RunoutPath& path,
                           const std::function<void(double, const FlowDiagnostics2D&)>& progress) {
  if (!(o.endTime > integ.time())) throw ShallowError("runout: end time must lie after the start");
  if (!(o.outputInterval > 0.0)) throw ShallowError("runout: output interval must be > 0");
  const ShallowModel2D& model = integ.model();
  const Grid2D& g = model.grid();
  const std::size_t n = static_cast<std::size_t>(g.cells());
  RunoutRecord2D r;
  r.peakDepth.assign(n, 0.0);
  r.peakSpeed.assign(n, 0.0);
  r.arrivalTime.assign(n, std::numeric_limits<double>::quiet_NaN());
  double v0 = 0.0;
  auto sample = [&](const FlowDiagnostics2D& d) {
    r.time.push_back(integ.time());
    r.front.push_back(d.front);
    r.volume.push_back(d.volume);
    r.outflow.push_back(d.outflow);
    r.kineticEnergy.push_back(d.kineticEnergy);
    r.maxSpeed.push_back(d.maxSpeed);
    r.wetArea.push_back(d.wetArea);
    r.activeTiles.push_back(model.activeTileCount());
  };
  // Diagnostics and peak maps in one sweep of the active cells (the rest of the grid is dry).
  auto observe = [&](const double* U) {
    const FlowDiagnostics2D now = sweep(model, U, path, o.coveredDepth, &r.peakDepth, &r.peakSpeed, &r.arrivalTime, integ.time());
    if (std::isnan(r.outflowStart) && now.outflow > 1e-12 * std::max(v0, 1e-300)) r.outflowStart = integ.time();
    return now;
  };
  auto snapshot = [&](const double* U) {
    std::vector<double> h, u, v;
    model.fields(U, h, u, v);
    r.snapshotTimes.push_back(integ.time());
    r.snapshotDepth.push_back(std::move(h));
    r.snapshotU.push_back(std::move(u));
    r.snapshotV.push_back(std::move(v));
  };
  FlowDiagnostics2D d = observe(integ.state());
  v0 = d.volume;
  sample(d);
  snapshot(integ.state());
  const double sampleInterval = o.outputInterval / 20.0;
  double nextSample = integ.time() + sampleInterval, nextSnapshot = integ.time() + o.outputInterval;
  double peakKE = d.kineticEnergy;
  r.stopReason = "end time";
  // ERKStep can land a hair short of a stop time; within a billionth of the output interval of
  // the end (or of a snapshot time) counts as there, so no sliver step follows.
  const double slack = 1e-9 * o.outputInterval;
  while (integ.time() < o.endTime - slack) {
    integ.step(std::min(o.endTime, nextSnapshot));
    d = observe(integ.state());
    if (integ.time() >= nextSample - 1e-12) {
      nextSample = integ.time() + sampleInterval;
      sample(d);
    }
    if (integ.time() >= nextSnapshot - slack) {
      snapshot(integ.state());
      nextSnapshot += o.outputInterval;
    }
    if (progress) progress(integ.time(), d);
    peakKE = std::max(peakKE, d.kineticEnergy);
    if (model.staticEquilibrium()) {
      r.stopReason = "static equilibrium";
      break;
    }
    if (o.stopKineticFraction > 0.0 && peakKE > 0.0 && d.kineticEnergy < o.stopKineticFraction * peakKE &&
        d.kineticEnergy < peakKE) {
      r.stopReason = "kinetic energy";
      break;
    }
  }
  if (r.time.back() != integ.time()) sample(d);
  if (integ.time() - r.snapshotTimes.back() > slack) snapshot(integ.state());
  for (int k = 0; k < kBoundaries; ++k) r.outflowByBoundary[static_cast<std::size_t>(k)] = integ.state()[model.outflowOffset() + k];
  r.stopTime = integ.time();
  r.statistics = integ.statistics();
  r.peakKineticEnergy = peakKE;
  r.resizes = integ.resizes();
  return r;
}

RunoutSummary2D summarize2D(const Grid2D& grid, const Surface& surface, const RunoutPath& path,
                            const RunoutRecord2D& r, const std::vector<double>& h0, const std::vector<double>& h1,
                            double threshold) {
  RunoutSummary2D s;
  const double dA = grid.dx * grid.dy;
  struct Moments {
    double volume = 0.0, normal = 0.0, along = 0.0, z = 0.0, front = -1e300, frontZ = 0.0, area = 0.0, maxH = 0.0;
    double topZ = -1e300, topAlong = 0.0;
  };
  auto moments = [&](const std::vector<double>& h) {
    Moments m;
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i) {
        const double v = h[static_cast<std::size_t>(grid.index(i, j))];
        if (!(v > 0.0)) continue;
        const double x = grid.xc(i), y = grid.yc(j);
        const SurfacePoint p = surface.at(x, y);
        const double H = v * p.secTheta();
        m.volume += H * dA;
        m.normal += v * dA;
        m.along += H * dA * path.along(x, y);
        m.z += H * dA * p.b;
        m.maxH = std::max(m.maxH, v);
        if (p.b > m.topZ) {
          m.topZ = p.b;
          m.topAlong = path.along(x, y);
        }
        if (v > threshold) {
          m.area += dA;
          const double a = path.along(x, y);
          if (a > m.front) {
            m.front = a;
            m.frontZ = p.b;
          }
        }
      }
    if (m.volume > 0.0) {
      m.along /= m.volume;
      m.z /= m.volume;
    }
    return m;
  };
  const Moments m0 = moments(h0), m1 = moments(h1);
  s.volume = m0.volume;
  s.volumeNormal = m0.normal;
  s.frontInitial = m0.front;
  s.frontFinal = m1.volume > 0.0 ? m1.front : m0.front;
  s.runoutDistance = s.frontFinal - s.frontInitial;
  s.maxThickness = m1.maxH;
  s.depositArea = m1.area;
  s.comTravel = m1.volume > 0.0 ? m1.along - m0.along : 0.0;
  s.depositVolume = m1.volume;
  // The farthest point reached: the cell farthest along the path whose peak depth exceeded the
  // threshold (the release counts: a flow that never moves reaches its own front).
  s.releaseTopAlong = m0.topAlong;
  s.releaseTopZ = m0.topZ;
  s.reachAlong = -1e300;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(grid.index(i, j));
      const double peak = r.peakDepth.empty() ? h1[k] : r.peakDepth[k];
      if (!(std::max(peak, h0[k]) > threshold)) continue;
      const double a = path.along(grid.xc(i), grid.yc(j));
      if (a > s.reachAlong) {
        s.reachAlong = a;
        s.reachZ = surface.at(grid.xc(i), grid.yc(j)).b;
      }
    }
  if (s.reachAlong < -1e299) {
    s.reachAlong = s.releaseTopAlong;
    s.reachZ = s.releaseTopZ;
  }
  s.reachLength = s.reachAlong - s.releaseTopAlong;
  s.angleOfReachDeg = runoutAngleDeg(s.releaseTopZ - s.reachZ, s.reachLength);
  s.comDrop = m1.volume > 0.0 ? m0.z - m1.z : 0.0;
  s.travelAngleDeg = runoutAngleDeg(s.comDrop, s.comTravel);
  s.stopTime = r.stopTime;
  const double out = r.outflow.empty() ? 0.0 : r.outflow.back();
  const double vEnd = r.volume.empty() ? m1.volume : r.volume.back();
  const double vStart = r.volume.empty() ? m0.volume : r.volume.front();
  s.volumeError = vStart > 0.0 ? (vEnd + out - vStart) / vStart : 0.0;
  s.outflowFraction = vStart > 0.0 ? out / vStart : 0.0;
  s.lowerBound = s.outflowFraction > 1e-9;
  s.atRest = r.stopReason != "end time";
  s.finalMaxSpeed = r.maxSpeed.empty() ? 0.0 : r.maxSpeed.back();
  s.finalKineticFraction = r.peakKineticEnergy > 0.0 && !r.kineticEnergy.empty() ? r.kineticEnergy.back() / r.peakKineticEnergy : 0.0;
  return s;
}

}  // namespace granflow::shallow
