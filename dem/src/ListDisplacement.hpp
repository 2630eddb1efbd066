#pragma once
// The Verlet list's displacement test as one vector pass (ListDisplacement.cpp, compiled without
// trap semantics so that its selects vectorise).
#include <cstddef>

namespace granflow::dem {

/// The largest squared minimum-image displacement of points [b, e) from their reference
/// (x0, y0, z0), each direction periodic when its L > 0.
double largestDisplacement2(const double* x, const double* y, const double* z, const double* x0, const double* y0,
                            const double* z0, std::size_t b, std::size_t e, double Lx, double Ly, double Lz);

}  // namespace granflow::dem
