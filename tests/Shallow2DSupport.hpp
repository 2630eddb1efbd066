#pragma once
// Helpers for the 2-D shallow-solver tests: fields on a grid, moments in bed coordinates.
#include <cmath>
#include <functional>
#include <vector>

#include "granflow/shallow/Integrator2D.hpp"

namespace granflow::test {

/// h(i, j) from f(x, y) at cell centres.
inline std::vector<double> sampleField(const shallow::Grid2D& g, const std::function<double(double, double)>& f) {
  std::vector<double> h(static_cast<std::size_t>(g.cells()));
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) h[static_cast<std::size_t>(g.index(i, j))] = f(g.xc(i), g.yc(j));
  return h;
}

/// Volume-weighted moments of the mass in the plane's bed coordinates (s = xi / cos theta
/// along the fall line, eta across), for a plane of slope theta in a frame.
struct BedMoments {
  double volume = 0.0, s = 0.0, eta = 0.0, varS = 0.0, varEta = 0.0;
};

inline BedMoments bedMoments(const shallow::ShallowModel2D& model, const double* U, const shallow::SurfaceFrame& frame,
                             double theta) {
  const auto& g = model.grid();
  double w = 0.0, ws = 0.0, we = 0.0, wss = 0.0, wee = 0.0;
  model.forEachCell(U, [&](const shallow::CellState& c) {
    if (!(c.H > 0.0)) return;
    const double x = g.xc(c.i), y = g.yc(c.j);
    const double s = frame.xi(x, y) / std::cos(theta), e = frame.eta(x, y);
    const double m = c.H * g.dx * g.dy;  // h dA_bed = H dA_horizontal
    w += m;
    ws += m * s;
    we += m * e;
    wss += m * s * s;
    wee += m * e * e;
  });
  BedMoments b;
  b.volume = w;
  b.s = ws / w;
  b.eta = we / w;
  b.varS = wss / w - b.s * b.s;
  b.varEta = wee / w - b.eta * b.eta;
  return b;
}

inline double totalVolume(const shallow::ShallowModel2D& model, const double* U) {
  double v = 0.0;
  model.forEachCell(U, [&](const shallow::CellState& c) { v += c.H; });
  return v * model.grid().dx * model.grid().dy;
}

inline double outflowVolume(const shallow::ShallowModel2D& model, const double* U) {
  double v = 0.0;
  for (int k = 0; k < shallow::kGridEdges; ++k) v += U[model.outflowOffset() + k];
  return v;
}

}  // namespace granflow::test
