// The frictionless elliptic paraboloid cap on an inclined plane (alpha = 1, K constant) stays
// a paraboloid h = (2V / pi a b)(1 - xi^2 - eta^2) in bed coordinates, with
//   x_c'' = g sin(theta),  a'' = 4 K g V cos(theta) / (pi a^2 b),  b'' = 4 K g V cos(theta) / (pi a b^2)
// (docs/shallow-2d.md); with Coulomb friction and a fast downslope start, x_c'' = g (sin - mu cos).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <limits>

#include "Shallow2DSupport.hpp"
#include "ShallowSupport.hpp"
#include "granflow/shallow/EllipticCap.hpp"

using namespace granflow;
using namespace granflow::shallow;
using granflow::test::kDeg;
using granflow::test::kG;

namespace {

using CapErrors = EllipticCapErrors;

CapErrors runCap(double dx, double azimuthDeg, double mu, double u0, double t) {
  EllipticCapCase c;
  c.dx = dx;
  c.azimuthDeg = azimuthDeg;
  c.mu = mu;
  c.u0 = u0;
  c.t = t;
  return runEllipticCap(c);
}

}  // namespace

TEST_CASE("The frictionless elliptic cap follows its ODEs, errors falling with the mesh", "[shallow][2d][cap]") {
  const CapErrors coarse = runCap(0.1, 0.0, 0.0, 0.0, 0.8);
  const CapErrors fine = runCap(0.05, 0.0, 0.0, 0.0, 0.8);
  CAPTURE(coarse.centre, coarse.a, coarse.b, fine.centre, fine.a, fine.b);
  CHECK(fine.centre < 2e-3);
  CHECK(std::fabs(fine.a) < 1e-2);
  CHECK(std::fabs(fine.b) < 1e-2);
  CHECK(std::fabs(fine.a) < std::fabs(coarse.a));
  CHECK(std::fabs(fine.b) < std::fabs(coarse.b));
}

TEST_CASE("The elliptic cap with its fall line 30 deg off the grid axes", "[shallow][2d][cap]") {
  const CapErrors e = runCap(0.05, 30.0, 0.0, 0.0, 0.8);
  CAPTURE(e.centre, e.a, e.b);
  CHECK(e.centre < 2e-3);
  CHECK(std::fabs(e.a) < 1e-2);
  CHECK(std::fabs(e.b) < 1e-2);
}

TEST_CASE("A Coulomb cap started fast downslope follows x_c'' = g (sin - mu cos)", "[shallow][2d][cap]") {
  // At 20 m/s downslope the friction points down the fall line to within the spreading
  // speeds' share of the velocity: the centre follows the ODE, and the axes spread as the
  // frictionless cap's at the same speed and mesh (a fast cap on a fixed grid also diffuses,
  // which the frictionless case at rest measures separately). The remaining ~1 % on the axes is
  // the friction's lateral component (mu g cos(theta) b' eta / |V|), measured independent of
  // the mesh (1.97 % at dx = 0.05, 1.41 % at 0.025 against the ODE).
  const double mu = 0.3;
  const CapErrors e = runCap(0.05, 0.0, mu, 20.0, 0.5);
  const CapErrors f = runCap(0.05, 0.0, 0.0, 20.0, 0.5);
  CAPTURE(e.centre, e.a, e.b, e.travel, f.a, f.b);
  CHECK(e.centre < 2e-3);
  CHECK(std::fabs(e.a - f.a) < 2e-2);
  CHECK(std::fabs(e.b - f.b) < 2e-2);
}
