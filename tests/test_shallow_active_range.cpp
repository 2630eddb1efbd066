// The 1-D active and work ranges: fixed-step runs work only on the cells that may hold
// material, less the settled cells of a held deposit, and must give bitwise the results of the
// sweep over every cell.
#include <catch2/catch.hpp>

#include <cstring>

#include "ShallowSupport.hpp"
#include "granflow/flowrule/Calibration.hpp"
#include "granflow/flowrule/FrictionLaw.hpp"
#include "granflow/shallow/Release.hpp"

using namespace granflow;
using namespace granflow::shallow;
using granflow::test::kDeg;

namespace {

struct Trace {
  std::vector<std::vector<double>> states;
  std::vector<ShallowModel::CellRange> ranges, work;
  std::vector<double> times;
  long activeCellSteps = 0, workCellSteps = 0;  // summed over the steps taken
};

// Runs `steps` steps and keeps the state, range and time after every one.
Trace run(ShallowModel& model, const std::vector<double>& U0, TimeMethod method, bool activeRange, int steps,
          bool skipSettled = true) {
  TimeOptions o;
  o.method = method;
  o.maxStep = 1.0;
  o.activeRange = activeRange;
  o.skipSettled = skipSettled;
  ErkIntegrator integ(model, U0, 0.0, o);
  Trace t;
  for (int k = 0; k < steps; ++k) {
    t.activeCellSteps += model.activeRange().end - model.activeRange().begin;
    t.workCellSteps += model.workRange().end - model.workRange().begin;
    integ.step(1e9);
    t.work.push_back(model.workRange());
    t.states.push_back(integ.stateCopy());
    t.ranges.push_back(model.activeRange());
    t.times.push_back(integ.time());
  }
  return t;
}

bool bitwiseEqual(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// The first step after which the two runs differ in a bit of the state or the time; -1: none.
int firstDifference(const Trace& a, const Trace& b) {
  REQUIRE(a.states.size() == b.states.size());
  for (std::size_t k = 0; k < a.states.size(); ++k)
    if (!bitwiseEqual(a.states[k], b.states[k]) || a.times[k] != b.times[k]) return static_cast<int>(k);
  return -1;
}

void checkSame(const Trace& on, const Trace& off, int cells) {
  CHECK(firstDifference(on, off) == -1);
  // Not vacuous: the range started inside the mesh and grew; off, it is the whole mesh.
  CHECK(on.ranges.front().begin > 0);
  CHECK(on.ranges.front().end < cells);
  CHECK(on.ranges.back().end > on.ranges.front().end);
  CHECK(off.ranges.front().begin == 0);
  CHECK(off.ranges.front().end == cells);
}

}  // namespace

TEST_CASE("The active range gives bitwise the sweep over every cell: Pouliquen-Forterre runout to rest",
          "[shallow][active]") {
  // A cap on a 32 degree slope onto a plane, as the main job: flow, deposit, held faces.
  const SlopeToPlane topo(32.0 * kDeg, 1.5, 0.2, 2.0);
  const flowrule::Calibration& cal = flowrule::embeddedCalibration();
  const flowrule::PouliquenForterreFriction pf(cal.at(1.0, flowrule::FlowRuleOptions{}), 1e-3);
  const Mesh mesh{0.0, topo.length() / 400, 400};
  ModelParameters p;
  p.particleDiameter = 5e-4;
  p.velocityEpsilon = 1e-10;
  const std::vector<double> U0 = releaseState(mesh, {Release::Shape::Cap, 0.00133, 0.2, 0.2});
  for (TimeMethod method : {TimeMethod::SspRk3, TimeMethod::SspRk2, TimeMethod::ForwardEuler}) {
    INFO(timeMethodName(method));
    ShallowModel model(mesh, topo, pf, p, {hllFlux, Limiter::Minmod}, Boundary{}, Boundary{});
    const Trace on = run(model, U0, method, true, 1500);
    const Trace off = run(model, U0, method, false, 1500);
    checkSame(on, off, mesh.cells);
    CHECK(diagnose(model, on.states.back().data(), 0.0).front > 1.4);  // it reached the foot of the slope
  }
}

TEST_CASE("The active range gives bitwise the sweep over every cell: through an outflow end and against a wall",
          "[shallow][active]") {
  const SlopeToPlane topo(35.0 * kDeg, 6.0, 0.0, 0.0);
  const flowrule::CoulombFriction coulomb(std::tan(20.0 * kDeg));
  const Mesh mesh{0.0, topo.length() / 300, 300};
  const std::vector<double> U0 = releaseState(mesh, {Release::Shape::Cap, 0.05, 2.0, 0.6});
  Boundary wall;
  wall.kind = BoundaryKind::Wall;
  for (bool walled : {false, true}) {
    INFO((walled ? "wall" : "outflow") << " at the downslope end");
    for (const auto flux : {hllFlux, rusanovFlux}) {
      ShallowModel model(mesh, topo, coulomb, ModelParameters{}, {flux, Limiter::VanLeer}, Boundary{},
                         walled ? wall : Boundary{});
      const Trace on = run(model, U0, TimeMethod::SspRk3, true, 1200);
      const Trace off = run(model, U0, TimeMethod::SspRk3, false, 1200);
      checkSame(on, off, mesh.cells);
      CHECK(on.ranges.back().end == mesh.cells);  // the flow reached the end
      const double out = on.states.back()[static_cast<std::size_t>(2 * mesh.cells)];
      if (walled) CHECK(out == 0.0);
      else CHECK(out > 0.01);  // and part of it left
    }
  }
}

namespace {
// Settled skipping on against off (both with the active range): bitwise the same states, and
// the work range left out `minSkipped` of the active cell-steps at least.
void checkSettledSkipping(ShallowModel& model, const std::vector<double>& U0, TimeMethod method, int steps,
                          double minSkipped) {
  const Trace on = run(model, U0, method, true, steps, true);
  const Trace off = run(model, U0, method, true, steps, false);
  CHECK(firstDifference(on, off) == -1);
  CHECK(off.workCellSteps == off.activeCellSteps);
  const double skipped = 1.0 - static_cast<double>(on.workCellSteps) / static_cast<double>(on.activeCellSteps);
  INFO("cell-steps skipped: " << skipped);
  CHECK(skipped >= minSkipped);
  // The work range lies within the active range, and is the whole of it where nothing is held.
  CHECK(on.work.front().begin >= on.ranges.front().begin);
  CHECK(on.work.back().end <= on.ranges.back().end);
}
}  // namespace

TEST_CASE("Settled cells left out of the step give bitwise the full step: Pouliquen-Forterre runout to rest",
          "[shallow][active][settled]") {
  // The main job's lab release to rest (22 s at 1000 cells; 400 here): the deposit's tail
  // settles while the front still creeps.
  const SlopeToPlane topo(32.0 * kDeg, 1.5, 0.2, 2.0);
  const flowrule::Calibration& cal = flowrule::embeddedCalibration();
  ModelParameters p;
  p.particleDiameter = 5e-4;
  p.velocityEpsilon = 1e-10;
  const Mesh mesh{0.0, topo.length() / 400, 400};
  const std::vector<double> U0 = releaseState(mesh, {Release::Shape::Cap, 0.00133, 0.2, 0.2});
  for (double ar : {1.0, 3.0}) {
    const flowrule::PouliquenForterreFriction pf(cal.at(ar, flowrule::FlowRuleOptions{}), 1e-3);
    for (TimeMethod method : {TimeMethod::SspRk3, TimeMethod::SspRk2, TimeMethod::ForwardEuler}) {
      INFO("AR " << ar << ", " << timeMethodName(method));
      ShallowModel model(mesh, topo, pf, p, {hllFlux, Limiter::Minmod}, Boundary{}, Boundary{});
      // AR 1 is at rest after ~2500 steps of ssprk3, AR 3 after ~700: both run past it.
      checkSettledSkipping(model, U0, method, 3000, 0.5);  // measured 0.63-0.97
    }
  }
}

TEST_CASE("Settled cells left out of the step give bitwise the full step: Coulomb deposits, and a pile against a wall",
          "[shallow][active][settled]") {
  // Coulomb friction (tan 30 deg) from 35 degrees onto a plane, van Leer, both Riemann solvers:
  // the deposit settles on the plane from its rear.
  const flowrule::CoulombFriction coulomb(std::tan(30.0 * kDeg));
  for (const auto flux : {hllFlux, rusanovFlux}) {
    INFO((flux == hllFlux ? "HLL" : "Rusanov"));
    const SlopeToPlane plane(35.0 * kDeg, 3.0, 0.5, 2.5);
    ShallowModel onPlane(Mesh{0.0, plane.length() / 300, 300}, plane, coulomb, ModelParameters{},
                         {flux, Limiter::VanLeer}, Boundary{}, Boundary{});
    checkSettledSkipping(onPlane, releaseState(onPlane.mesh(), {Release::Shape::Cap, 0.05, 1.0, 0.6}),
                         TimeMethod::SspRk3, 3000, 0.2);  // measured 0.27
    // Into a wall at the foot of a 6 m slope: the pile grows back from the wall, whose cell
    // never settles (its face beyond is the boundary), so the range keeps the pile's front.
    const SlopeToPlane slope(35.0 * kDeg, 6.0, 0.0, 0.0);
    Boundary wall;
    wall.kind = BoundaryKind::Wall;
    ShallowModel walled(Mesh{0.0, slope.length() / 300, 300}, slope, coulomb, ModelParameters{},
                        {flux, Limiter::VanLeer}, Boundary{}, wall);
    checkSettledSkipping(walled, releaseState(walled.mesh(), {Release::Shape::Cap, 0.05, 2.0, 0.6}),
                         TimeMethod::SspRk3, 3000, 0.02);  // measured 0.033
  }
}
