#pragma once
// The sphere integrator's two passes (velocity Verlet, docs/physics.md §3): the first half kick
// with the drift, and the second half kick with the run's loss and finiteness checks. Loops over
// plain arrays without branches, compiled to vector code (SphereKicks.cpp); every sphere gets the
// operations of a one-sphere step, so results do not depend on how the spheres are split.
#include "granflow/dem/Particles.hpp"

#include <cstddef>

namespace granflow::dem {

/// Spheres [b, e): v += (dt/2) F/m, w += (dt/2) T/I, x += dt v, each coordinate kept in [0, L)
/// of a periodic direction (L > 0; a particle moves far less than L in one step).
void kickDrift(Particles& p, std::size_t b, std::size_t e, double dt, double Lx, double Ly, double Lz);

/// Spheres [b, e): the second half kick; true if a moving sphere is below lossBelowZ or a value
/// is not finite.
bool kickCheck(Particles& p, std::size_t b, std::size_t e, double dt, double lossBelowZ);

}  // namespace granflow::dem
