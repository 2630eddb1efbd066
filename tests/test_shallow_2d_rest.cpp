// Friction in 2-D: a pile held on a slope whose fall line is off the grid axes keeps its shape;
// the static hold compares the magnitude of the driving force (not each component) with the
// static friction; a runout does not depend on the grid's orientation.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "Shallow2DSupport.hpp"
#include "ShallowSupport.hpp"

using namespace granflow;
using namespace granflow::shallow;
using granflow::test::kDeg;
using granflow::test::kG;

TEST_CASE("A pile held by friction on a slope 30 deg off the grid axes stays unchanged for 1e4 steps",
          "[shallow][2d][rest]") {
  const double theta = 20.0 * kDeg;
  const SurfaceFrame frame{30.0 * kDeg, 2.4, 2.4};
  const InclinedPlaneSurface plane(theta, std::numeric_limits<double>::infinity(), 0.0, frame);
  const flowrule::CoulombFriction coulomb(std::tan(30.0 * kDeg));
  const Grid2D grid{0.0, 0.0, 0.1, 0.1, 48, 48};
  ShallowModel2D model(grid, plane, coulomb, ModelParameters{}, {hllFlux, Limiter::Minmod}, {true, 8});
  // A tent in bed coordinates: rising 0.3 upslope, falling 0.15 downslope, sides 0.15, flat top.
  // Driving force / (g cos) = |(tan 20 - dh/ds, -dh/deta)| <= 0.54 < tan 30 on every face.
  const double c = std::cos(theta);
  const std::vector<double> h0 = test::sampleField(grid, [&](double x, double y) {
    const double s = frame.xi(x, y) / c, e = frame.eta(x, y);
    const double h = std::min({0.25, 0.3 * (s + 1.4), 0.15 * (1.4 - s), 0.15 * (1.5 - std::fabs(e))});
    return std::max(h, 0.0);
  });
  const std::vector<double> U0 = model.initialState(h0);
  TimeOptions opt;
  opt.maxStep = 1.0;
  ErkIntegrator2D integ(model, U0, 0.0, opt);
  REQUIRE(model.heldFaces() > 0);
  const std::vector<double> start = integ.stateCopy();
  double worst = 0.0;
  for (int k = 0; k < 10000; ++k) {
    integ.step(1e9);
    if (k % 100 != 99) continue;
    const std::vector<double> now = integ.stateCopy();
    REQUIRE(now.size() == start.size());
    for (std::size_t l = 0; l < now.size(); ++l) worst = std::max(worst, std::fabs(now[l] - start[l]));
  }
  CHECK(worst == 0.0);
}

TEST_CASE("A layer whose driving force is within friction per component but not in magnitude slides",
          "[shallow][2d][rest]") {
  // tan 25 = 0.466 > tan 22 = 0.404, but along each grid axis (fall line at 45 deg) the
  // slope's share is 0.466 / sqrt 2 = 0.33 < 0.404: a per-component hold would keep it.
  const double theta = 25.0 * kDeg, mu = std::tan(22.0 * kDeg);
  const SurfaceFrame frame{45.0 * kDeg, 3.0, 3.0};
  const InclinedPlaneSurface plane(theta, std::numeric_limits<double>::infinity(), 0.0, frame);
  const flowrule::CoulombFriction coulomb(mu);
  const Grid2D grid{0.0, 0.0, 0.1, 0.1, 64, 64};
  ShallowModel2D model(grid, plane, coulomb, ModelParameters{}, {hllFlux, Limiter::Minmod}, {true, 8});
  const double c = std::cos(theta);
  // A wide, thin layer (0.02 m): its edges hardly spread, so the centre slides as a block.
  const std::vector<double> h0 = test::sampleField(grid, [&](double x, double y) {
    const double s = frame.xi(x, y) / c, e = frame.eta(x, y);
    return std::fabs(s) < 1.0 && std::fabs(e) < 1.0 ? 0.02 : 0.0;
  });
  const std::vector<double> U0 = model.initialState(h0);
  const PlaneMoments m0 = planeMoments(model, U0.data(), frame, theta);
  TimeOptions opt;
  ErkIntegrator2D integ(model, U0, 0.0, opt);
  const double t = 1.0;
  while (integ.time() < t - 1e-12) integ.step(t);
  const PlaneMoments m1 = planeMoments(model, integ.state(), frame, theta);
  const double expected = 0.5 * kG * (std::sin(theta) - mu * std::cos(theta)) * t * t;  // 0.27 m
  CAPTURE(m1.s - m0.s, expected, m1.eta - m0.eta);
  CHECK(m1.s - m0.s == Approx(expected).epsilon(0.05));
  CHECK(std::fabs(m1.eta - m0.eta) < 1e-3 * expected);
}

namespace {
// Front travel (m along the fall line, horizontal) of a cap released on a 35 deg slope that
// meets a horizontal runout plane at xi = 5 m, run to rest, with the fall line at `azimuth`.
double runoutAt(double azimuthDeg, const flowrule::FrictionLaw& law) {
  const double theta = 35.0 * kDeg;
  const SurfaceFrame frame{azimuthDeg * kDeg, 0.0, 0.0};
  const InclinedPlaneSurface surface(theta, 5.0, 2.0, frame);
  const double dx = 0.1;
  // Grid covering xi in [-1.5, 13], eta in [-3, 3] in any orientation.
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (double xi : {-1.5, 13.0})
    for (double eta : {-3.0, 3.0}) {
      x0 = std::min(x0, frame.x(xi, eta));
      x1 = std::max(x1, frame.x(xi, eta));
      y0 = std::min(y0, frame.y(xi, eta));
      y1 = std::max(y1, frame.y(xi, eta));
    }
  const Grid2D grid{x0, y0, dx, dx, static_cast<int>(std::ceil((x1 - x0) / dx)), static_cast<int>(std::ceil((y1 - y0) / dx))};
  ShallowModel2D model(grid, surface, law, ModelParameters{}, {hllFlux, Limiter::Minmod});
  const double c = std::cos(theta);
  const std::vector<double> h0 = test::sampleField(grid, [&](double x, double y) {
    const double s = frame.xi(x, y) / c, e = frame.eta(x, y);
    const double r = s * s + e * e;
    return r < 1.0 ? 0.5 * (1.0 - r) : 0.0;
  });
  const std::vector<double> U0 = model.initialState(h0);
  TimeOptions opt;
  ErkIntegrator2D integ(model, U0, 0.0, opt);
  const double tEnd = 8.0;
  while (integ.time() < tEnd - 1e-12) {
    integ.step(tEnd);
    bool moving = false;
    model.forEachCell(integ.state(), [&](const CellState& cs) { moving = moving || cs.Mx != 0.0 || cs.My != 0.0; });
    if (!moving) break;
  }
  double front = -1e9;
  model.forEachCell(integ.state(), [&](const CellState& cs) {
    if (cs.h > 1e-3) front = std::max(front, frame.xi(grid.xc(cs.i), grid.yc(cs.j)));
  });
  return front - 1.0 * c;
}
}  // namespace

TEST_CASE("The same runout with the fall line at 0 and 45 deg to the grid agrees within 2 %", "[shallow][2d][rest]") {
  const flowrule::CoulombFriction coulomb(std::tan(30.0 * kDeg));
  const double r0 = runoutAt(0.0, coulomb), r45 = runoutAt(45.0, coulomb);
  CAPTURE(r0, r45);
  CHECK(r0 > 5.0);  // the front reached the runout plane
  CHECK(r45 == Approx(r0).epsilon(0.02));
}
