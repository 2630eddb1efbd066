#pragma once
// The clump integrator's passes over bodies (docs/physics.md §3), as SphereKicks.hpp's for
// spheres: the first half kick of the momenta with the centres' drift, and the second half kick
// with the run's loss and finiteness checks. Branch-free loops over the bodies' arrays, compiled
// to vector code (BodyKicks.cpp); every body gets the operations of a one-body step, so results do
// not depend on how the bodies are split. The free rotation and the spheres' placement that follow
// the drift are Bodies' and RigidRotation's.
#include "granflow/dem/Bodies.hpp"

#include <cstddef>

namespace granflow::dem {

/// Bodies [b0, b1): v += (dt/2) F/m, L += (dt/2) T, x += dt v, x and y kept in [0, L) of a
/// periodic direction (L > 0; 0: open).
void kickDriftBodies(Bodies& B, std::size_t b0, std::size_t b1, double dt, double Lx, double Ly);

/// Bodies [b0, b1): the second half kick of v and L; true if a centre is below lossBelowZ or a
/// value is not finite.
bool kickCheckBodies(Bodies& B, std::size_t b0, std::size_t b1, double dt, double lossBelowZ);

}  // namespace granflow::dem
