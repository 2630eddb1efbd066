#pragma once
// The Verlet list's validity test as one vector pass (ListDisplacement.cpp, compiled without
// trap semantics so that its selects vectorise).
#include <cstddef>

namespace granflow::dem {

/// What the test reads: positions now and at the build, the spheres' inverse masses (0: fixed),
/// the periodic lengths (0: open), the frame the test measures moving spheres from (sphere i's
/// frame displacement (ax + bx z0_i, Uy, Uz): the list's frame velocity times the time since the
/// build), the largest moving radius, the z band in which a moving sphere can touch a fixed one,
/// and the skin.
struct ListDisplacementTest {
  const double *x, *y, *z, *x0, *y0, *z0, *invMass;
  double Lx, Ly, Lz;
  double ax, bx, Uy, Uz;
  double rMaxMoving;
  double bandLo, bandHi;
  double skin;
};

/// Whether a pair of spheres [b, e) with one another or with a fixed sphere may have come closer
/// than the list's reach since the build (NeighborList::needsBuild): a moving sphere displaced
/// from its frame by more than the frame's share of the skin, or, inside the fixed spheres'
/// band, displaced by more than the skin itself.
bool listMayMissPairs(const ListDisplacementTest& t, std::size_t b, std::size_t e);

struct DisplacementVerdicts {
  bool first, second;
};

/// listMayMissPairs for two tests of the same spheres that differ only in their references, the
/// frame's displacement since them (ax, Uy, Uz) and the skin (the list's and a near list's,
/// NearPairs.hpp), in one pass: each sphere's position and mass are read once.
DisplacementVerdicts twoReferencesMayMiss(const ListDisplacementTest& first, const ListDisplacementTest& second, std::size_t b,
                                          std::size_t e);

}  // namespace granflow::dem
