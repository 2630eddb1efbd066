#pragma once
// Free rigid-body rotation: exact for an axisymmetric body (symmetricFreeRotation, the engine's
// rods), and for any body by the NO_SQUISH splitting (Miller, Eleftheriou, Pattnaik, Ndirango,
// Newns & Martyna 2002, J. Chem. Phys. 116, 8649): the rotor Hamiltonian is split into
// rotations about the body's principal axes, applied as R3(dt/2) R2(dt/2) R1(dt) R2(dt/2)
// R3(dt/2) to the unit quaternion q and its conjugate momentum p = 2 q (0, L_body). Each
// sub-rotation is exact, so |q| = 1 and the space-frame angular momentum are kept to round-off;
// the scheme is symplectic and time-reversible. Torques enter as half kicks of L in the space
// frame around it (velocity Verlet).
#include <array>
#include <cstddef>

namespace granflow::dem {

using Quaternion = std::array<double, 4>;  ///< (w, x, y, z), body to space
using Vector3 = std::array<double, 3>;

/// Rows of the body-to-space rotation of a unit quaternion (R b = q b q*).
using RotationMatrix = std::array<std::array<double, 3>, 3>;
RotationMatrix rotationMatrix(const Quaternion& q);
inline Vector3 apply(const RotationMatrix& R, const Vector3& b) {
  return {R[0][0] * b[0] + R[0][1] * b[1] + R[0][2] * b[2], R[1][0] * b[0] + R[1][1] * b[1] + R[1][2] * b[2],
          R[2][0] * b[0] + R[2][1] * b[1] + R[2][2] * b[2]};
}
inline Vector3 applyTransposed(const RotationMatrix& R, const Vector3& v) {
  return {R[0][0] * v[0] + R[1][0] * v[1] + R[2][0] * v[2], R[0][1] * v[0] + R[1][1] * v[1] + R[2][1] * v[2],
          R[0][2] * v[0] + R[1][2] * v[1] + R[2][2] * v[2]};
}

/// The body x axis in space, R e_x (a rod's axis): the first column of rotationMatrix(q).
inline Vector3 bodyAxis(const Quaternion& q) {
  return {1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]), 2.0 * (q[1] * q[2] + q[0] * q[3]), 2.0 * (q[1] * q[3] - q[0] * q[2])};
}

/// Body-frame vector b rotated to the space frame by q.
Vector3 rotateToSpace(const Quaternion& q, const Vector3& b);
/// Space-frame vector v in the body frame of q.
Vector3 rotateToBody(const Quaternion& q, const Vector3& v);

/// Advances q by dt under torque-free rotation with space-frame angular momentum L (unchanged
/// by a free rotation in exact arithmetic; returned through L to carry the round-off).
/// `inertia` holds the principal moments (body x, y, z).
void freeRotation(Quaternion& q, Vector3& L, const Vector3& inertia, double dt);

/// Bodies per block of the vectorised free rotation: four AVX2 registers per quantity, so four
/// independent chains of the five sub-rotations overlap (the rotation is bound by their latency;
/// 4 -> 8 -> 16 lanes gave 1 : 1.13 : 1.18 of the AR 1.5 rod step on one thread, 32 no more).
constexpr int kRotationLanes = 16;
/// The orientations, momenta and moments of kRotationLanes bodies, one lane each (a structure
/// of arrays, so the rotation runs across bodies in vector registers).
struct RotationBlock {
  alignas(32) double q[4][kRotationLanes];
  alignas(32) double L[3][kRotationLanes];
  alignas(32) double inertia[3][kRotationLanes];
  void set(int j, const Quaternion& qj, const Vector3& Lj, const Vector3& Ij) {
    for (int i = 0; i < 4; ++i) q[i][j] = qj[static_cast<std::size_t>(i)];
    for (int i = 0; i < 3; ++i) {
      L[i][j] = Lj[static_cast<std::size_t>(i)];
      inertia[i][j] = Ij[static_cast<std::size_t>(i)];
    }
  }
  void get(int j, Quaternion& qj, Vector3& Lj) const {
    for (int i = 0; i < 4; ++i) qj[static_cast<std::size_t>(i)] = q[i][j];
    for (int i = 0; i < 3; ++i) Lj[static_cast<std::size_t>(i)] = L[i][j];
  }
};
/// freeRotation of every lane of the block. Each lane gets exactly the operations of one body
/// (the single-body freeRotation runs a block too), so a body's result depends neither on its
/// lane nor on the other lanes, and a run's bits not on how bodies fall into blocks.
void freeRotation(RotationBlock& block, double dt);

/// The exact torque-free rotation of axisymmetric bodies about body x (inertia[1] == inertia[2]
/// and all moments positive in every lane: the rods of RodShape), for time dt. The space-frame
/// L is constant and the motion is a precession about L at |L| / I_perp composed with a spin
/// about the body axis at (L . e)(1 / I_axial - 1 / I_perp), e the axis in space:
///   q(t + dt) = (cos a, sin a L / |L|) q(t) (cos b, sin b, 0, 0),
///   a = |L| dt / (2 I_perp), b = (L . e) (1 / I_axial - 1 / I_perp) dt / 2,
/// formed from |L|^2 (no square root, no division by |L|) with series sines and cosines, so it
/// costs a third of NO_SQUISH's five sub-rotations and has no splitting error; L is not touched.
/// Each lane gets exactly the operations of one body, as freeRotation.
void symmetricFreeRotation(RotationBlock& block, double dt);
/// The same for one body (a block with the body in every lane).
void symmetricFreeRotation(Quaternion& q, const Vector3& L, const Vector3& inertia, double dt);

/// What placing the spheres of an axisymmetric rod needs (spheres on body x, inertia[1] ==
/// inertia[2]): its axis e = R e_x in space, its angular velocity w = L / I_perp + (1 / I_axial
/// - 1 / I_perp)(L . e) e and w x e = (L x e) / I_perp (a sphere at c + s e moves at v + s w x e).
struct RodFrameBlock {
  alignas(32) double e[3][kRotationLanes];
  alignas(32) double w[3][kRotationLanes];
  alignas(32) double we[3][kRotationLanes];
};
/// The rod frames of every lane of B (each lane exactly the operations of one body).
void rodFrames(const RotationBlock& B, RodFrameBlock& F);

/// Each lane's rotation matrix (row-major: R[3 r + c][lane]) and space-frame angular velocity
/// w = R diag(1/I) R^T L (zero about an axis of zero moment): what placing a body's spheres
/// needs, for a block of bodies at a time in vector registers.
struct BodyFrameBlock {
  alignas(32) double R[9][kRotationLanes];
  alignas(32) double w[3][kRotationLanes];
};
/// The frames of every lane of B (as freeRotation: each lane exactly the operations of one body).
void bodyFrames(const RotationBlock& B, BodyFrameBlock& F);

/// Angular velocity in the space frame for angular momentum L, with q's rotation matrix
/// (callers that also rotate offsets form R once).
inline Vector3 angularVelocity(const RotationMatrix& R, const Vector3& L, const Vector3& I) {
  const Vector3 Lb = applyTransposed(R, L);
  return apply(R, {I[0] > 0.0 ? Lb[0] / I[0] : 0.0, I[1] > 0.0 ? Lb[1] / I[1] : 0.0, I[2] > 0.0 ? Lb[2] / I[2] : 0.0});
}
/// Angular velocity in the space frame for angular momentum L.
Vector3 angularVelocity(const Quaternion& q, const Vector3& L, const Vector3& inertia);

}  // namespace granflow::dem
