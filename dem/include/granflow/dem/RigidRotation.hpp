#pragma once
// Free rigid-body rotation by the NO_SQUISH splitting (Miller, Eleftheriou, Pattnaik, Ndirango,
// Newns & Martyna 2002, J. Chem. Phys. 116, 8649): the rotor Hamiltonian is split into
// rotations about the body's principal axes, applied as R3(dt/2) R2(dt/2) R1(dt) R2(dt/2)
// R3(dt/2) to the unit quaternion q and its conjugate momentum p = 2 q (0, L_body). Each
// sub-rotation is exact, so |q| = 1 and the space-frame angular momentum are kept to round-off;
// the scheme is symplectic and time-reversible. Torques enter as half kicks of L in the space
// frame around it (velocity Verlet).
#include <array>

namespace granflow::dem {

using Quaternion = std::array<double, 4>;  ///< (w, x, y, z), body to space
using Vector3 = std::array<double, 3>;

/// Body-frame vector b rotated to the space frame by q.
Vector3 rotateToSpace(const Quaternion& q, const Vector3& b);
/// Space-frame vector v in the body frame of q.
Vector3 rotateToBody(const Quaternion& q, const Vector3& v);

/// Advances q by dt under torque-free rotation with space-frame angular momentum L (unchanged
/// by a free rotation in exact arithmetic; returned through L to carry the round-off).
/// `inertia` holds the principal moments (body x, y, z).
void freeRotation(Quaternion& q, Vector3& L, const Vector3& inertia, double dt);

/// Angular velocity in the space frame for angular momentum L.
Vector3 angularVelocity(const Quaternion& q, const Vector3& L, const Vector3& inertia);

}  // namespace granflow::dem
