#include "BodyKicks.hpp"

#include "granflow/dem/NeighborList.hpp"

#include <cmath>

namespace granflow::dem {

// Restrict pointers and -fno-trapping-math (dem/CMakeLists.txt) let GCC vectorise these loops;
// in DemEngine.cpp they stayed scalar (6.4 % and 4.1 % of an AR 1.5 rod step, perf 2026-12-25).
void kickDriftBodies(Bodies& B, std::size_t b0, std::size_t b1, double dt, double Lx, double Ly) {
  const double h = 0.5 * dt;
  double* __restrict x = B.x.data();
  double* __restrict y = B.y.data();
  double* __restrict z = B.z.data();
  double* __restrict vx = B.vx.data();
  double* __restrict vy = B.vy.data();
  double* __restrict vz = B.vz.data();
  double* __restrict L = B.L.data()->data();
  const double* __restrict fx = B.fx.data();
  const double* __restrict fy = B.fy.data();
  const double* __restrict fz = B.fz.data();
  const double* __restrict T = B.torque.data()->data();
  const double* __restrict invMass = B.invMass.data();
#pragma omp simd
  for (std::size_t b = b0; b < b1; ++b) {
    const double im = invMass[b];
    vx[b] += h * fx[b] * im; vy[b] += h * fy[b] * im; vz[b] += h * fz[b] * im;
    L[3 * b] += h * T[3 * b]; L[3 * b + 1] += h * T[3 * b + 1]; L[3 * b + 2] += h * T[3 * b + 2];
    x[b] = Box::intoBox(x[b] + dt * vx[b], Lx);
    y[b] = Box::intoBox(y[b] + dt * vy[b], Ly);
    z[b] += dt * vz[b];
  }
}

bool kickCheckBodies(Bodies& B, std::size_t b0, std::size_t b1, double dt, double lossBelowZ) {
  const double h = 0.5 * dt;
  const double* __restrict x = B.x.data();
  const double* __restrict z = B.z.data();
  double* __restrict vx = B.vx.data();
  double* __restrict vy = B.vy.data();
  double* __restrict vz = B.vz.data();
  double* __restrict L = B.L.data()->data();
  const double* __restrict fx = B.fx.data();
  const double* __restrict fy = B.fy.data();
  const double* __restrict fz = B.fz.data();
  const double* __restrict T = B.torque.data()->data();
  const double* __restrict invMass = B.invMass.data();
  int bad = 0;
#pragma omp simd reduction(| : bad)
  for (std::size_t b = b0; b < b1; ++b) {
    const double im = invMass[b];
    vx[b] += h * fx[b] * im; vy[b] += h * fy[b] * im; vz[b] += h * fz[b] * im;
    L[3 * b] += h * T[3 * b]; L[3 * b + 1] += h * T[3 * b + 1]; L[3 * b + 2] += h * T[3 * b + 2];
    // !(a < b) is true for NaN as well; a non-finite value makes the sum non-finite.
    const double probe = x[b] + z[b] + vx[b] + vz[b] + L[3 * b + 1];
    bad |= static_cast<int>(z[b] < lossBelowZ) | static_cast<int>(!(std::fabs(probe) < 1e300));
  }
  return bad != 0;
}

}  // namespace granflow::dem
