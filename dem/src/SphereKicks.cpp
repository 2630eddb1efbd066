#include "SphereKicks.hpp"

#include "granflow/dem/NeighborList.hpp"

#include <cmath>

namespace granflow::dem {

// Each pass declares its own restrict pointers: sharing them through a struct of pointers and a
// member half kick (ef52480) kept the loops vectorised but cost 5-7 % of a steady-flow step.
void kickDrift(Particles& p, std::size_t b, std::size_t e, double dt, double Lx, double Ly, double Lz) {
  const double h = 0.5 * dt;
  double* __restrict x = p.x.data();
  double* __restrict y = p.y.data();
  double* __restrict z = p.z.data();
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict vz = p.vz.data();
  double* __restrict wx = p.wx.data();
  double* __restrict wy = p.wy.data();
  double* __restrict wz = p.wz.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict fz = p.fz.data();
  const double* __restrict tx = p.tx.data();
  const double* __restrict ty = p.ty.data();
  const double* __restrict tz = p.tz.data();
  const double* __restrict invMass = p.invMass.data();
  const double* __restrict invInertia = p.invInertia.data();
  // A non-periodic direction has L = 0 here, whatever its sign in the box.
  const double Px = Lx > 0.0 ? Lx : 0.0, Py = Ly > 0.0 ? Ly : 0.0, Pz = Lz > 0.0 ? Lz : 0.0;
#pragma omp simd
  for (std::size_t i = b; i < e; ++i) {
    const double im = invMass[i], ii = invInertia[i];
    vx[i] += h * fx[i] * im; vy[i] += h * fy[i] * im; vz[i] += h * fz[i] * im;
    wx[i] += h * tx[i] * ii; wy[i] += h * ty[i] * ii; wz[i] += h * tz[i] * ii;
    x[i] = Box::intoBox(x[i] + dt * vx[i], Px);
    y[i] = Box::intoBox(y[i] + dt * vy[i], Py);
    z[i] = Box::intoBox(z[i] + dt * vz[i], Pz);
  }
}

bool kickCheck(Particles& p, std::size_t b, std::size_t e, double dt, double lossBelowZ) {
  const double h = 0.5 * dt;
  const double* __restrict x = p.x.data();
  const double* __restrict z = p.z.data();
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict vz = p.vz.data();
  double* __restrict wx = p.wx.data();
  double* __restrict wy = p.wy.data();
  double* __restrict wz = p.wz.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict fz = p.fz.data();
  const double* __restrict tx = p.tx.data();
  const double* __restrict ty = p.ty.data();
  const double* __restrict tz = p.tz.data();
  const double* __restrict invMass = p.invMass.data();
  const double* __restrict invInertia = p.invInertia.data();
  int bad = 0;
#pragma omp simd reduction(| : bad)
  for (std::size_t i = b; i < e; ++i) {
    const double im = invMass[i], ii = invInertia[i];
    vx[i] += h * fx[i] * im; vy[i] += h * fy[i] * im; vz[i] += h * fz[i] * im;
    wx[i] += h * tx[i] * ii; wy[i] += h * ty[i] * ii; wz[i] += h * tz[i] * ii;
    // !(a < b) is true for NaN as well; a non-finite value makes the sum non-finite.
    const double probe = x[i] + z[i] + vx[i] + vz[i];
    bad |= static_cast<int>(z[i] < lossBelowZ && im > 0.0) | static_cast<int>(!(std::fabs(probe) < 1e300));
  }
  return bad != 0;
}

}  // namespace granflow::dem
