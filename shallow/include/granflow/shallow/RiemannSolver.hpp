#pragma once
// Approximate Riemann solvers for the depth-averaged granular equations (paper Eqs. 5-6):
//   U = (h, q),  F(U) = (q, alpha q u + g' h^2 / 2),  g' = K g cos(theta),
// with wave speeds alpha u -+ sqrt(alpha (alpha - 1) u^2 + g' h).
// One solver per file, one signature (Clawpack style); a 2-D mesh calls them along face normals.
// In 2-D the velocity along the face (v) is a passive scalar of the normal problem: its flux
// h u v is upwinded by the same waves and returned as `transverse`. The 1-D solver leaves v = 0
// and never reads `transverse`, so its mass and momentum fluxes are computed exactly as before.
#include <cmath>

namespace granflow::shallow {

/// One side of a face: depth, velocity (desingularised), pressure coefficient g'.
struct FaceState {
  double h = 0.0, u = 0.0;
  double v = 0.0;  ///< velocity along the face (2-D only)
};

struct FaceFlux {
  double mass = 0.0, momentum = 0.0;
  double transverse = 0.0;  ///< flux of h v (2-D only)
};

struct FluxParameters {
  double gPrime = 9.81;  ///< K g cos(theta) at the face
  double alpha = 1.0;    ///< momentum shape factor
};

inline double soundSpeed(const FaceState& s, const FluxParameters& p) {
  return std::sqrt(std::max(0.0, p.alpha * (p.alpha - 1.0) * s.u * s.u + p.gPrime * s.h));
}

inline FaceFlux physicalFlux(const FaceState& s, const FluxParameters& p) {
  return {s.h * s.u, p.alpha * s.h * s.u * s.u + 0.5 * p.gPrime * s.h * s.h, p.alpha * s.h * s.u * s.v};
}

using RiemannSolver = FaceFlux (*)(const FaceState& left, const FaceState& right, const FluxParameters& p);

/// HLL with Davis speed estimates, and the exact dry-front speeds u -+ 2c next to a dry side.
FaceFlux hllFlux(const FaceState& left, const FaceState& right, const FluxParameters& p);
/// Rusanov (local Lax-Friedrichs).
FaceFlux rusanovFlux(const FaceState& left, const FaceState& right, const FluxParameters& p);

}  // namespace granflow::shallow
