// A bed sampled on a raster is the analytic bed it samples: derivatives exact for quadratics, and
// a 2-D run on a sampled bowl follows the run on the analytic bowl (the curvature term included),
// its kinetic energy bounded by the released potential energy.
#include <catch2/catch.hpp>

#include <cmath>

#include "Shallow2DSupport.hpp"
#include "ShallowSupport.hpp"
#include "granflow/shallow/RasterSurface.hpp"

using namespace granflow;
using namespace granflow::shallow;
using granflow::test::kDeg;

TEST_CASE("A raster sampled from a quadratic bed has its gradient and Hessian exactly", "[shallow][2d][terrain]") {
  const BowlSurface bowl(20.0, 35.0, SurfaceFrame{25.0 * kDeg, 0.3, -0.2});
  const Grid2D g{-5.0, -4.0, 0.25, 0.25, 40, 32};
  const RasterSurface r(g, test::sampleField(g, [&](double x, double y) { return bowl.at(x, y).b; }), "sampled bowl");
  // Two cells from the edge: the edge cells' gradients are one-sided, so their neighbours'
  // Hessians are not exact.
  for (int j = 2; j < g.ny - 2; j += 5)
    for (int i = 2; i < g.nx - 2; i += 7) {
      const SurfacePoint a = bowl.at(g.xc(i), g.yc(j)), b = r.at(g.xc(i), g.yc(j));
      CHECK(b.b == Approx(a.b).margin(1e-12));
      CHECK(b.bx == Approx(a.bx).margin(1e-12));
      CHECK(b.by == Approx(a.by).margin(1e-12));
      CHECK(b.bxx == Approx(a.bxx).margin(1e-12));
      CHECK(b.bxy == Approx(a.bxy).margin(1e-12));
      CHECK(b.byy == Approx(a.byy).margin(1e-12));
    }
}

TEST_CASE("A run on a sampled bowl follows the run on the analytic bowl", "[shallow][2d][terrain]") {
  // A cap released off-centre in a frictionless bowl (radii 3 m and 5 m) sloshes across it;
  // the raster's Hessian is the central difference of its gradient, exact here, so the two runs
  // differ only by the gradient's O(dx^2) error and must agree closely over a period.
  const BowlSurface bowl(3.0, 5.0, SurfaceFrame{0.0, 0.0, 0.0});
  const Grid2D g{-2.0, -2.0, 0.05, 0.05, 80, 80};
  const RasterSurface dem(g, test::sampleField(g, [&](double x, double y) { return bowl.at(x, y).b; }), "sampled bowl");
  const flowrule::CoulombFriction none(0.0);
  auto cap = test::sampleField(g, [](double x, double y) {
    const double r2 = (x - 0.6) * (x - 0.6) + y * y;
    return r2 < 0.16 ? 0.05 * (1.0 - r2 / 0.16) : 0.0;
  });
  ShallowModel2D analytic(g, bowl, none, ModelParameters{}, {hllFlux, Limiter::Minmod}, {true, 8});
  ShallowModel2D sampled(g, dem, none, ModelParameters{}, {hllFlux, Limiter::Minmod}, {true, 8});
  ErkIntegrator2D a(analytic, analytic.initialState(cap), 0.0, TimeOptions{});
  ErkIntegrator2D b(sampled, sampled.initialState(cap), 0.0, TimeOptions{});
  auto centre = [](const ShallowModel2D& m, const double* U) {
    double v = 0.0, x = 0.0;
    m.forEachCell(U, [&](const CellState& c) {
      v += c.H;
      x += c.H * m.grid().xc(c.i);
    });
    return x / v;
  };
  // Potential energy of the release above the bowl's bottom bounds the kinetic energy.
  double potential = 0.0;
  analytic.forEachCell(a.state(), [&](const CellState& c) { potential += 9.81 * c.H * bowl.at(g.xc(c.i), g.yc(c.j)).b; });
  double worstKE = 0.0;
  const double period = 2.0 * M_PI * std::sqrt(3.0 / 9.81);  // a point mass across the 3 m radius
  for (double t = 0.25; t <= period + 1e-9; t += 0.25) {
    while (a.time() < t - 1e-12) a.step(t);
    while (b.time() < t - 1e-12) b.step(t);
    CHECK(centre(sampled, b.state()) == Approx(centre(analytic, a.state())).margin(0.01));
    double ke = 0.0;
    sampled.forEachCell(b.state(), [&](const CellState& c) { ke += 0.5 * c.H * c.speed * c.speed; });
    worstKE = std::max(worstKE, ke / potential);
  }
  CHECK(worstKE < 1.0);
  // After a period the centre is back near its start (the slosh of a point mass, less the spread).
  CHECK(centre(sampled, b.state()) > 0.3);
}
