#pragma once
// Particle snapshots in dem.h5, an H5MD-like layout (documented in docs/dem-output.md):
//   /particles/all/{position,velocity,omega}/value  [S, N, 3]   d, sqrt(g d), 1/tau
//   /particles/all/{position,velocity,omega}/{time [S] (tau), step [S]}
//   /particles/all/radius [N] (d), /particles/all/body [N] (body id; a sphere is its own body),
//   /particles/all/fixed [N] (1 for the base), /particles/all/box/edges [3] (L, W, 0 = open)
//   rods: /particles/all/orientation/value [S, N, 4] (each sphere's body quaternion) and
//   /particles/all/axis/value [S, N, 3] (the unit rod axis in space)
// and an XDMF sidecar (dem.xdmf) that opens them in ParaView as a time series of points with
// their fields.
#include <string>
#include <vector>

#include "granflow/app/DemCheckpoint.hpp"
#include "granflow/dem/NeighborList.hpp"
#include "granflow/dem/Particles.hpp"

namespace granflow::app {

class Hdf5Writer;

/// The unit rod axis in space (the body x axis rotated by q) of each quaternion (w, x, y, z) in
/// a flat array of them; 3 values per quaternion.
std::vector<double> rodAxes(const std::vector<double>& quaternions);

void writeSnapshots(Hdf5Writer& h5, const std::vector<DemSnapshot>& snapshots, const dem::Particles& particles, std::size_t baseCount,
                    const dem::Box& box);

/// The XDMF 3 text for `snapshots` stored in `h5Name` (relative to the XDMF file).
std::string snapshotsXdmf(const std::string& h5Name, std::size_t count, std::size_t particles, const std::vector<DemSnapshot>& snapshots);

}  // namespace granflow::app
