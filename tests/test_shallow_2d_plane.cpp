// The 2-D solver on planes against the 1-D solver: a release uniform across a plane whose
// fall line is a grid axis is the 1-D run (the scheme reduces to the 1-D one operation for
// operation), and on a slope with a runout plane the horizontal grid agrees with the 1-D
// arc-length mesh at a converged mesh.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "Shallow2DSupport.hpp"
#include "ShallowSupport.hpp"
#include "granflow/shallow/Release.hpp"

using namespace granflow;
using namespace granflow::shallow;
using granflow::test::kDeg;

namespace {

struct PlaneCase {
  double thetaDeg, muDeg, tEnd;
};

}  // namespace

TEST_CASE("A release uniform across a grid-aligned plane is the 1-D run to 1e-10", "[shallow][2d]") {
  for (const PlaneCase pc : {PlaneCase{30.0, 20.0, 1.5}, PlaneCase{20.0, 25.0, 2.5}}) {
    CAPTURE(pc.thetaDeg, pc.muDeg);
    const double theta = pc.thetaDeg * kDeg;
    const flowrule::CoulombFriction coulomb(std::tan(pc.muDeg * kDeg));
    const ModelParameters params;
    const SpatialScheme scheme{hllFlux, Limiter::Minmod};
    // 1-D: arc length s in [0, 20) m, 200 cells.
    const Mesh mesh{0.0, 0.1, 200};
    const SlopeToPlane slope(theta, 1e3, 0.0, 0.0);
    ShallowModel m1(mesh, slope, coulomb, params, scheme, Boundary{}, Boundary{});
    Release rel;
    rel.volume = 1.0;
    rel.center = 5.0;
    rel.length = 4.0;
    const std::vector<double> U1 = releaseState(mesh, rel);
    // 2-D: x = s cos(theta), 200 x 8 cells, the 1-D cell averages in every row.
    const Grid2D grid{0.0, 0.0, mesh.ds * std::cos(theta), 0.5, 200, 8};
    const InclinedPlaneSurface plane(theta, std::numeric_limits<double>::infinity(), 0.0, SurfaceFrame{});
    ShallowModel2D m2(grid, plane, coulomb, params, scheme, {true, 8});
    std::vector<double> h0(static_cast<std::size_t>(grid.cells()));
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i) h0[static_cast<std::size_t>(grid.index(i, j))] = U1[static_cast<std::size_t>(i)];
    const std::vector<double> U2 = m2.initialState(h0);
    // A fixed step below both CFL limits, so both runs take the same steps.
    TimeOptions opt;
    opt.maxStep = 1e-3;
    ErkIntegrator i1(m1, U1, 0.0, TimeMethod::SspRk3, opt.cfl, opt.maxStep);
    ErkIntegrator2D i2(m2, U2, 0.0, opt);
    double worstH = 0.0, worstQ = 0.0, hMax = rel.maxDepth(), qMax = 0.0;
    std::vector<double> h, ux, uy;
    int steps = 0;
    while (i1.time() < pc.tEnd - 1e-12) {
      REQUIRE(m2.stableStep(i2.state(), opt.cfl) > opt.maxStep);
      const double d1 = i1.step(pc.tEnd), d2 = i2.step(pc.tEnd);
      REQUIRE(d1 == d2);
      ++steps;
      if (steps % 50 != 0 && i1.time() < pc.tEnd - 1e-12) continue;
      m2.fields(i2.state(), h, ux, uy);
      const ConstStateView s1(i1.state(), mesh.cells);
      std::vector<double> Mx(static_cast<std::size_t>(grid.cells()), 0.0);
      m2.forEachCell(i2.state(), [&](const CellState& c) { Mx[static_cast<std::size_t>(grid.index(c.i, c.j))] = c.Mx; });
      for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i) {
          const std::size_t k = static_cast<std::size_t>(grid.index(i, j));
          qMax = std::max(qMax, std::fabs(s1.q[i]));
          worstH = std::max(worstH, std::fabs(h[k] - s1.h[i]));
          worstQ = std::max(worstQ, std::fabs(Mx[k] - s1.q[i]));  // H u_x = h u_s
          REQUIRE(uy[k] == 0.0);
        }
    }
    CHECK(worstH <= 1e-10 * hMax);
    CHECK(worstQ <= 1e-10 * qMax);
    // The 1-D run did something: it moved (or spread and stopped).
    CHECK(qMax > 0.05);
    // Volume: 2-D volume is per horizontal area times the row width; the same per unit width.
    const double v2 = test::totalVolume(m2, i2.state()) / (grid.ny * grid.dy);
    double v1 = 0.0;
    for (int i = 0; i < mesh.cells; ++i) v1 += i1.state()[i] * mesh.ds;
    CHECK(v2 == Approx(v1).epsilon(1e-12));
  }
}
