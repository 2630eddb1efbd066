#include "granflow/shallow/Diagnostics.hpp"

#include <algorithm>
#include <cmath>

namespace granflow::shallow {

FlowDiagnostics diagnose(const ShallowModel& model, const double* U, double threshold, double edgeFraction) {
  const Mesh& m = model.mesh();
  const ConstStateView s(U, m.cells);
  FlowDiagnostics d;
  d.allAtRest = true;
  double moment = 0.0;
  int first = -1, last = -1;
  // Cells outside the active range are dry: leaving them out changes no sum by a bit.
  const ShallowModel::CellRange& active = model.activeRange();
  for (int i = active.begin; i < active.end; ++i) {
    const double h = s.h[i];
    const double u = model.velocity(h, s.q[i]);
    d.volume += h * m.ds;
    moment += h * m.center(i) * m.ds;
    d.kineticEnergy += 0.5 * h * u * u * m.ds;
    d.maxDepth = std::max(d.maxDepth, h);
    d.maxSpeed = std::max(d.maxSpeed, std::fabs(u));
    if (s.q[i] != 0.0) d.allAtRest = false;
    if (h > threshold) {
      if (first < 0) first = i;
      last = i;
    }
  }
  d.outflow = U[2 * m.cells];
  d.staticEquilibrium = d.allAtRest && model.heldFaces() == m.cells + 1;
  d.centroid = d.volume > 0.0 ? moment / d.volume : 0.0;
  d.empty = first < 0;
  if (!d.empty) {
    d.rear = m.face(first);
    d.front = m.face(last + 1);
  }
  if (edgeFraction > 0.0 && d.volume > 0.0) {
    const double target = edgeFraction * d.volume;
    auto edge = [&](bool fromRight) {
      double acc = 0.0;
      for (int k = 0; k < active.end - active.begin; ++k) {
        const int i = fromRight ? active.end - 1 - k : active.begin + k;
        const double v = s.h[i] * m.ds;
        if (acc + v >= target) {
          const double w = v > 0.0 ? (target - acc) / v : 0.0;  // fraction of this cell beyond the edge
          return fromRight ? m.face(i + 1) - w * m.ds : m.face(i) + w * m.ds;
        }
        acc += v;
      }
      return fromRight ? m.face(0) : m.face(m.cells);
    };
    d.front = edge(true);
    d.rear = edge(false);
    d.empty = false;
  }
  return d;
}

}  // namespace granflow::shallow
