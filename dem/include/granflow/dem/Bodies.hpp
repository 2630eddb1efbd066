#pragma once
// Rigid clumps of spheres (rods, docs/physics.md §2) as a structure of arrays. Each body owns a
// contiguous range of sub-spheres in Particles; contacts are computed between sub-spheres
// (history keyed by sub-sphere pair, no intra-body pairs) and gathered to the body, which is
// integrated by velocity Verlet (translation) and, for the rotation (RigidRotation.hpp), the
// exact symmetric top for rods and NO_SQUISH for any other body.
// A scene of spheres has no Bodies at all: the engine's sphere path carries no orientation and
// no body maps.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "granflow/dem/Particles.hpp"
#include "granflow/dem/RigidRotation.hpp"
#include "granflow/dem/RodShape.hpp"

namespace granflow::dem {

struct Bodies {
  std::vector<double> x, y, z;      ///< centre of mass, d
  std::vector<double> vx, vy, vz;   ///< sqrt(g d)
  std::vector<Quaternion> q;        ///< body to space
  std::vector<Vector3> L;           ///< angular momentum, space frame, m d sqrt(g d)
  std::vector<double> fx, fy, fz;   ///< total force, m g
  std::vector<Vector3> torque;      ///< about the centre of mass, space frame, m g d
  std::vector<double> mass, invMass;
  std::vector<Vector3> inertia;     ///< principal moments (body x = rod axis)
  std::vector<std::uint32_t> first, count;  ///< sub-spheres [first, first + count) in Particles
  std::vector<Vector3> offset;      ///< body-frame offset of each sub-sphere, indexed by particle - firstParticle
  std::size_t firstParticle = 0;    ///< particles before this index (the base) belong to no body
  std::size_t size() const { return x.size(); }

  /// Adds a rod of `shape` at centre c with orientation q; its spheres are appended to p.
  std::size_t add(Particles& p, const RodShape& shape, const Vector3& c, const Quaternion& q);
  /// True if every body is an axisymmetric rod on its body x axis (offsets (s, 0, 0), positive
  /// moments with inertia[1] == inertia[2]), as RodShape makes them: then the engine rotates them
  /// exactly (symmetricFreeRotation) and places and gathers their spheres along the axis.
  bool areRods() const;
  /// Positions and velocities of the spheres of bodies [b0, b1) from their states (periodic
  /// lengths Lx, Ly; 0 = open), kRotationLanes bodies at a time (loadRotationBlock,
  /// placeFromBlock): every path that places spheres goes through these, so they get the same bits.
  void placeSpheres(std::size_t b0, std::size_t b1, Particles& p, double Lx, double Ly) const;
  /// The spheres of the block B of bodies [b, b + lanes) placed from its orientations and
  /// momenta: the rods' frames and placement if `rods` (areRods()), else the general ones.
  void placeFromBlock(std::size_t b, int lanes, const RotationBlock& B, bool rods, Particles& p, double Lx, double Ly) const;
  /// Bodies [b, b + lanes) into the lanes of B (lanes <= kRotationLanes); the spare lanes repeat
  /// the last body (their results are dropped).
  void loadRotationBlock(std::size_t b, int lanes, RotationBlock& B) const;
  /// The total force and the torque about the centre of mass of bodies [b0, b1) from their
  /// spheres' forces and torques (each body's spheres summed in order).
  void gatherForces(std::size_t b0, std::size_t b1, const Particles& p, double Lx, double Ly);
  /// The same for rods (areRods()): the lever arm of a sphere at axial offset s is s e, so the
  /// torque is e x (sum of s f) plus the spheres' torques (no periodic images to resolve).
  /// `uniform` is uniformCount() of a range holding [b0, b1) (0: any layout); for 2 to 5 spheres
  /// per rod the bodies are then summed in vector lanes, with the same bits.
  void gatherRodForces(std::size_t b0, std::size_t b1, const Particles& p, std::uint32_t uniform);
  /// C if every body of [b0, b1) has C spheres, stored one after another from body b0's first
  /// (rods of one shape, as the chute makes them and the renumbering keeps them), else 0; the
  /// placement asks it of each block, the engine of all its bodies once.
  std::uint32_t uniformCount(std::size_t b0, std::size_t b1) const;
  /// The spheres of bodies [b, b + lanes) placed from their frames F (lane j: body b + j).
  void placeBlock(std::size_t b, int lanes, const BodyFrameBlock& F, Particles& p, double Lx, double Ly) const;
  /// The same for rods (areRods()) from their axes: a sphere at axial offset s is at c + s e.
  void placeRodBlock(std::size_t b, int lanes, const RodFrameBlock& F, Particles& p, double Lx, double Ly) const;
};

}  // namespace granflow::dem
