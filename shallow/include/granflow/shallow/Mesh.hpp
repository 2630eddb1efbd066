#pragma once
// A uniform 1-D finite-volume mesh along the slope-aligned (arc-length) coordinate s, and the
// layout of the state vector: all depths, then all discharges (structure of arrays), so a
// 2-D mesh later only changes the index maps, not the fluxes.
#include <cstddef>

namespace granflow::shallow {

/// Named state components (Clawpack style).
enum StateIndex : int { kDepth = 0, kDischarge = 1, kComponents = 2 };

struct Mesh {
  double s0 = 0.0;  ///< left edge, m
  double ds = 1.0;  ///< cell size, m
  int cells = 0;
  double center(int i) const { return s0 + (i + 0.5) * ds; }
  double face(int j) const { return s0 + j * ds; }
  double length() const { return cells * ds; }
};

/// Views of h (m) and q = h u (m^2/s) inside a state vector of 2 * cells values.
struct StateView {
  double* h;
  double* q;
  StateView(double* u, int cells) : h(u), q(u + cells) {}
};
struct ConstStateView {
  const double* h;
  const double* q;
  ConstStateView(const double* u, int cells) : h(u), q(u + cells) {}
};

}  // namespace granflow::shallow
