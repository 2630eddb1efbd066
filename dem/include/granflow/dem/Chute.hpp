#pragma once
// The periodic rough incline of docs/physics.md §2: L x W periodic in x and y (in units of the
// particle's major axis l_a: d for spheres, AR * l_c for rods), open top, a base
// of fixed spheres of diameter 1.6 d on a square lattice with spacings a_x = L/n_x,
// a_y = W/n_y (no seam at the periodic edges), centres at z = -0.8 d so that z = 0 is the
// plane through their tops (the datum of h = 2 sum z_i / n). Counts start from
// floor(L/1.6), floor(W/1.6) and grow along the wider spacing while a flowing (sub-)sphere
// could pass between four base spheres: 0.5 sqrt(a_x^2 + a_y^2) >= 0.8 + r_min.
// Rods (AR > 1) are rained in with uniformly random orientations; h, u are of their centres.
#include <array>
#include <memory>
#include <random>

#include <optional>

#include "granflow/dem/Bodies.hpp"
#include "granflow/dem/DemEngine.hpp"
#include "granflow/dem/NeighborList.hpp"
#include "granflow/dem/Particles.hpp"

namespace granflow::dem {

struct ChuteSpec {
  double L = 20.0, W = 5.0;    ///< in units of l_a (d for spheres)
  double aspectRatio = 1.0;    ///< 1: polydisperse spheres; > 1: rods of RodShape
  std::optional<int> spheresPerRod;  ///< P (unset: the rule of RodShape.hpp)
  double H = 20.0;             ///< target settled thickness, d
  double dMin = 0.9, dMax = 1.1;
  double packingFraction = 0.58;  ///< of the settled layer, to pick the particle count
  unsigned long long seed = 1;
};

struct Chute {
  Particles particles;
  std::optional<Bodies> bodies;  ///< rods only
  RodShape shape;                ///< of the rods (a unit sphere for AR = 1)
  Box box;
  int nx = 0, ny = 0;        ///< base lattice
  double ax = 0.0, ay = 0.0;
  std::size_t baseCount = 0;  ///< particles [0, baseCount) are the fixed base
  /// Flowing particles (spheres, or rods).
  std::size_t flowing() const { return bodies ? bodies->size() : particles.size() - baseCount; }
};

/// The counts buildChute(spec) gives, found without building it (to refuse or cost a chute
/// before its memory is taken): flowing bodies (spheres or rods), their spheres, the base's.
struct ChuteSize {
  std::size_t flowing = 0, spheres = 0, base = 0;
};
ChuteSize chuteSize(const ChuteSpec& spec);

/// The base lattice alone and, above it, the flowing spheres at random non-overlapping
/// positions in a loose column (to be rained onto the base by gravity: pluviation).
Chute buildChute(const ChuteSpec& spec);

/// h = 2 sum z_i / n over the flowing spheres (d).
double layerThickness(const Chute& chute, const Particles& p);
/// Mean velocity along x of the flowing spheres (sqrt(g d)).
double meanVelocity(const Chute& chute, const Particles& p);
/// The same for an engine's current state: of the spheres, or of the rods' centres of mass.
double layerThickness(const Chute& chute, const DemEngine& e);
double meanVelocity(const Chute& chute, const DemEngine& e);
/// A new engine on this chute's particles (and bodies) or on a later state of them.
std::unique_ptr<DemEngine> startEngine(const Particles& p, const std::optional<Bodies>& bodies, const DemSettings& s);
/// g (sin theta, 0, -cos theta).
std::array<double, 3> tiltedGravity(double thetaDeg);

}  // namespace granflow::dem
