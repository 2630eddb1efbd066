#pragma once
// Helpers for the 2-D shallow-solver tests: fields on a grid, moments in bed coordinates.
#include <cmath>
#include <functional>
#include <vector>

#include "granflow/shallow/EllipticCap.hpp"
#include "granflow/shallow/Integrator2D.hpp"

namespace granflow::test {

/// h(i, j) from f(x, y) at cell centres.
inline std::vector<double> sampleField(const shallow::Grid2D& g, const std::function<double(double, double)>& f) {
  std::vector<double> h(static_cast<std::size_t>(g.cells()));
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) h[static_cast<std::size_t>(g.index(i, j))] = f(g.xc(i), g.yc(j));
  return h;
}

inline double totalVolume(const shallow::ShallowModel2D& model, const double* U) {
  double v = 0.0;
  model.forEachCell(U, [&](const shallow::CellState& c) { v += c.H; });
  return v * model.grid().dx * model.grid().dy;
}

inline double outflowVolume(const shallow::ShallowModel2D& model, const double* U) {
  double v = 0.0;
  for (int k = 0; k < shallow::kBoundaries; ++k) v += U[model.outflowOffset() + k];
  return v;
}

}  // namespace granflow::test
