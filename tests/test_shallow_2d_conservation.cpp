// 2-D bookkeeping: mass to round-off with the outflow of each edge, h >= 0 at every step,
// bitwise mirror symmetry on a flat plane, the active set changing nothing, and a slope with
// a curved transition to a runout plane agreeing with the 1-D arc-length solver.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "Shallow2DSupport.hpp"
#include "ShallowSupport.hpp"
#include "granflow/shallow/RasterSurface.hpp"
#include "granflow/shallow/Release.hpp"

using namespace granflow;
using namespace granflow::shallow;
using granflow::test::kDeg;

TEST_CASE("2-D mass balance closes to round-off with each edge's outflow, and h >= 0 at every step",
          "[shallow][2d][conservation]") {
  // A cap on a 35 deg plane (fall line at 20 deg to x) sliding off the east edge, Coulomb 25 deg.
  const SurfaceFrame frame{20.0 * kDeg, 1.0, 2.0};
  const InclinedPlaneSurface plane(35.0 * kDeg, std::numeric_limits<double>::infinity(), 0.0, frame);
  const flowrule::CoulombFriction coulomb(std::tan(25.0 * kDeg));
  const Grid2D grid{0.0, 0.0, 0.1, 0.1, 60, 40};
  ShallowModel2D model(grid, plane, coulomb, ModelParameters{}, {hllFlux, Limiter::Minmod}, {true, 8});
  const std::vector<double> h0 = test::sampleField(grid, [&](double x, double y) {
    const double r = std::pow(frame.xi(x, y), 2) + std::pow(frame.eta(x, y), 2);
    return r < 0.64 ? 0.4 * (1.0 - r / 0.64) : 0.0;
  });
  const std::vector<double> U0 = model.initialState(h0);
  const double V0 = test::totalVolume(model, U0.data());
  ErkIntegrator2D integ(model, U0, 0.0, TimeOptions{});
  double worst = 0.0, minH = 0.0;
  while (integ.time() < 3.0 - 1e-12) {
    integ.step(3.0);
    const double V = test::totalVolume(model, integ.state()) + test::outflowVolume(model, integ.state());
    worst = std::max(worst, std::fabs(V - V0) / V0);
    model.forEachCell(integ.state(), [&](const CellState& c) { minH = std::min(minH, c.H); });
  }
  const double* U = integ.state();
  const double* out = U + model.outflowOffset();
  CAPTURE(out[0], out[1], out[2], out[3], integ.resizes());
  CHECK(worst < 1e-13);
  CHECK(minH == 0.0);
  // It left through the east and north edges (the fall line points east-north-east) and
  // nothing came in through the others.
  CHECK(out[static_cast<int>(OutflowBoundary::East)] > 0.3 * V0);
  CHECK(out[static_cast<int>(OutflowBoundary::North)] > 0.1 * V0);
  CHECK(out[static_cast<int>(OutflowBoundary::West)] >= 0.0);
  CHECK(out[static_cast<int>(OutflowBoundary::South)] >= 0.0);
  CHECK(integ.resizes() > 0);
}

TEST_CASE("Cells outside the domain (a DEM's nodata) stay empty and take what flows in as outflow",
          "[shallow][2d][conservation][terrain]") {
  // The same cap and plane as above, sampled as a raster DEM whose cells east of x = 4 m have no
  // data; against the analytic plane on a grid that ends at x = 4 m (an outflow edge). The flow
  // leaves supercritically, where HLL into a dry cell is the upwind flux, as through the edge.
  const SurfaceFrame frame{20.0 * kDeg, 1.0, 2.0};
  const InclinedPlaneSurface plane(35.0 * kDeg, std::numeric_limits<double>::infinity(), 0.0, frame);
  const flowrule::CoulombFriction coulomb(std::tan(25.0 * kDeg));
  const Grid2D wide{0.0, 0.0, 0.1, 0.1, 60, 40}, cut{0.0, 0.0, 0.1, 0.1, 40, 40};
  const RasterSurface dem(wide, test::sampleField(wide, [&](double x, double y) {
                            return x > 4.0 ? std::numeric_limits<double>::quiet_NaN() : plane.at(x, y).b;
                          }), "plane with a hole");
  auto cap = [&](const Grid2D& g) {
    return test::sampleField(g, [&](double x, double y) {
      const double r = std::pow(frame.xi(x, y), 2) + std::pow(frame.eta(x, y), 2);
      return r < 0.64 ? 0.4 * (1.0 - r / 0.64) : 0.0;
    });
  };
  ShallowModel2D holed(wide, dem, coulomb, ModelParameters{}, {hllFlux, Limiter::Minmod}, {true, 8});
  ShallowModel2D edged(cut, plane, coulomb, ModelParameters{}, {hllFlux, Limiter::Minmod}, {true, 8});
  const std::vector<double> U0 = holed.initialState(cap(wide));
  const double V0 = test::totalVolume(holed, U0.data());
  ErkIntegrator2D a(holed, U0, 0.0, TimeOptions{}), b(edged, edged.initialState(cap(cut)), 0.0, TimeOptions{});
  double worst = 0.0, outsideMass = 0.0;
  while (a.time() < 1.5 - 1e-12) {
    a.step(1.5);
    const double V = test::totalVolume(holed, a.state()) + test::outflowVolume(holed, a.state());
    worst = std::max(worst, std::fabs(V - V0) / V0);
    holed.forEachCell(a.state(), [&](const CellState& c) {
      if (c.geometry->outside) outsideMass += std::fabs(c.H);
    });
  }
  while (b.time() < 1.5 - 1e-12) b.step(1.5);
  const double* outA = a.state() + holed.outflowOffset();
  const double* outB = b.state() + edged.outflowOffset();
  const int east = static_cast<int>(OutflowBoundary::East), outside = static_cast<int>(OutflowBoundary::Outside);
  CAPTURE(outA[east], outA[outside], outB[east]);
  CHECK(worst < 1e-13);
  CHECK(outsideMass == 0.0);
  CHECK(outA[east] == 0.0);  // nothing reaches the grid's own east edge
  CHECK(outA[outside] > 0.05 * V0);
  CHECK(outA[outside] == Approx(outB[east]).epsilon(0.02));
  CHECK(outB[outside] == 0.0);
  // Material in a cell without data is refused.
  std::vector<double> bad(static_cast<std::size_t>(wide.cells()), 0.0);
  bad[static_cast<std::size_t>(wide.index(50, 20))] = 0.1;
  CHECK_THROWS_WITH(holed.initialState(bad), Catch::Contains("outside the domain"));
}

TEST_CASE("Active set on and off give bitwise identical results", "[shallow][2d][conservation]") {
  const SurfaceFrame frame{30.0 * kDeg, 1.5, 3.0};
  const InclinedPlaneSurface surface(32.0 * kDeg, 3.0, 1.0, frame);
  const flowrule::CoulombFriction coulomb(std::tan(27.0 * kDeg));
  const Grid2D grid{0.0, 0.0, 0.1, 0.1, 100, 70};
  std::vector<std::vector<double>> results;
  std::vector<int> tiles;
  for (bool active : {true, false}) {
    ShallowModel2D model(grid, surface, coulomb, ModelParameters{}, {hllFlux, Limiter::Minmod}, {active, 8});
    const std::vector<double> h0 = test::sampleField(grid, [&](double x, double y) {
      const double r = std::pow(frame.xi(x, y) / 0.8, 2) + std::pow(frame.eta(x, y) / 0.6, 2);
      return r < 1.0 ? 0.3 * (1.0 - r) : 0.0;
    });
    ErkIntegrator2D integ(model, model.initialState(h0), 0.0, TimeOptions{});
    int most = 0;
    for (int k = 0; k < 600; ++k) {
      integ.step(1e9);
      most = std::max(most, model.activeTileCount());
    }
    tiles.push_back(most);
    std::vector<double> h, ux, uy;
    model.fields(integ.state(), h, ux, uy);
    h.insert(h.end(), ux.begin(), ux.end());
    h.insert(h.end(), uy.begin(), uy.end());
    for (int k = 0; k < kBoundaries; ++k) h.push_back(integ.state()[model.outflowOffset() + k]);
    results.push_back(h);
  }
  CAPTURE(tiles[0], tiles[1]);
  CHECK(tiles[0] < tiles[1]);
  REQUIRE(results[0].size() == results[1].size());
  std::size_t differ = 0;
  for (std::size_t k = 0; k < results[0].size(); ++k) differ += results[0][k] != results[1][k] ? 1 : 0;
  CHECK(differ == 0);
}

TEST_CASE("On a flat plane a symmetric release stays bitwise mirror-symmetric and radially symmetric",
          "[shallow][2d][conservation]") {
  const InclinedPlaneSurface flat(0.0, std::numeric_limits<double>::infinity(), 0.0, SurfaceFrame{});
  const flowrule::CoulombFriction coulomb(std::tan(20.0 * kDeg));
  const int n = 64;
  const double dx = 0.1;
  const Grid2D grid{-0.5 * n * dx, -0.5 * n * dx, dx, dx, n, n};
  ShallowModel2D model(grid, flat, coulomb, ModelParameters{}, {hllFlux, Limiter::Minmod}, {true, 8});
  // Exactly symmetric cell positions: half-integer offsets from the centre times dx.
  std::vector<double> h0(static_cast<std::size_t>(grid.cells()));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double X = (i - 0.5 * (n - 1)) * dx, Y = (j - 0.5 * (n - 1)) * dx;
      const double r = X * X + Y * Y;
      h0[static_cast<std::size_t>(grid.index(i, j))] = r < 0.81 ? 0.5 * (1.0 - r / 0.81) : 0.0;
    }
  ErkIntegrator2D integ(model, model.initialState(h0), 0.0, TimeOptions{});
  for (int k = 0; k < 300; ++k) integ.step(1e9);
  std::vector<double> h, ux, uy;
  model.fields(integ.state(), h, ux, uy);
  auto at = [&](const std::vector<double>& f, int i, int j) { return f[static_cast<std::size_t>(grid.index(i, j))]; };
  std::size_t broken = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int mi = n - 1 - i, mj = n - 1 - j;
      broken += at(h, i, j) != at(h, mi, j) || at(ux, i, j) != -at(ux, mi, j) || at(uy, i, j) != at(uy, mi, j);
      broken += at(h, i, j) != at(h, i, mj) || at(uy, i, j) != -at(uy, i, mj) || at(ux, i, j) != at(ux, i, mj);
      broken += at(h, i, j) != at(h, j, i) || at(ux, i, j) != at(uy, j, i);
    }
  CHECK(broken == 0);
  // Radial symmetry to discretisation error: the front along an axis and along a diagonal.
  double rAxis = 0.0, rDiag = 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (at(h, i, j) <= 1e-3) continue;
      const double X = (i - 0.5 * (n - 1)) * dx;
      if (j == n / 2) rAxis = std::max(rAxis, X);
      if (i == j) rDiag = std::max(rDiag, X * std::sqrt(2.0));
    }
  CAPTURE(rAxis, rDiag);
  CHECK(rAxis > 1.2);  // it spread from 0.9 m
  CHECK(std::fabs(rAxis - rDiag) < 2.0 * dx);
}

TEST_CASE("A slope with a curved transition to a runout plane: 2-D on the horizontal grid within 1 % of 1-D",
          "[shallow][2d][conservation]") {
  // 1-D along the arc length; 2-D on a horizontal grid with the same bed z(x), a release
  // uniform across. Coulomb 25 deg on a 35 deg slope with a 3 m transition radius.
  const double theta = 35.0 * kDeg;
  const flowrule::CoulombFriction coulomb(std::tan(25.0 * kDeg));
  const double slopeLength = 8.0, radius = 3.0;
  const SlopeToPlane topo(theta, slopeLength, radius, 20.0);
  const Mesh mesh{0.0, 0.04, static_cast<int>(topo.length() / 0.04)};
  ShallowModel m1(mesh, topo, coulomb, ModelParameters{}, {hllFlux, Limiter::Minmod}, Boundary{}, Boundary{});
  Release rel;
  rel.volume = 1.0;
  rel.center = 3.0;
  rel.length = 3.0;
  const std::vector<double> U1 = releaseState(mesh, rel);
  ErkIntegrator i1(m1, U1, 0.0, TimeMethod::SspRk3, 0.45, 0.05);
  granflow::test::runTo(i1, 8.0, [](const ErkIntegrator&) {});
  const FlowDiagnostics d1 = diagnose(m1, i1.state(), 1e-3);
  const double front1 = topo.horizontal(d1.front);

  const InclinedPlaneSurface surface(theta, slopeLength * std::cos(theta), radius, SurfaceFrame{});
  const double dx = 0.04;
  const Grid2D grid{0.0, 0.0, dx, 0.25, static_cast<int>(topo.horizontal(topo.length()) / dx), 8};
  ShallowModel2D m2(grid, surface, coulomb, ModelParameters{}, {hllFlux, Limiter::Minmod}, {true, 16});
  // The same release, thickness normal to the bed at the arc length of each cell centre.
  std::vector<double> h0(static_cast<std::size_t>(grid.cells()), 0.0);
  for (int i = 0; i < grid.nx; ++i) {
    const double s = grid.xc(i) / std::cos(theta);  // on the plane part, where the release lies
    for (int j = 0; j < grid.ny; ++j) h0[static_cast<std::size_t>(grid.index(i, j))] = rel.depthAt(s);
  }
  ErkIntegrator2D i2(m2, m2.initialState(h0), 0.0, TimeOptions{});
  while (i2.time() < 8.0 - 1e-12) i2.step(8.0);
  double front2 = 0.0;
  m2.forEachCell(i2.state(), [&](const CellState& c) {
    if (c.h > 1e-3) front2 = std::max(front2, grid.x0 + (c.i + 1) * grid.dx);
  });
  const double start = rel.center * std::cos(theta);
  CAPTURE(front1, front2);
  CHECK(front1 > slopeLength * std::cos(theta) + radius * std::sin(theta));  // reached the runout plane
  CHECK(front2 - start == Approx(front1 - start).epsilon(0.01));
}
