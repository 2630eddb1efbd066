// The 1-D active range: fixed-step runs work only on the cells that may hold material, and
// must give bitwise the results of the sweep over every cell.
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
  std::vector<ShallowModel::CellRange> ranges;
  std::vector<double> times;
};

// Runs `steps` steps and keeps the state, range and time after every one.
Trace run(ShallowModel& model, const std::vector<double>& U0, TimeMethod method, bool activeRange, int steps) {
  TimeOptions o;
  o.method = method;
  o.maxStep = 1.0;
  o.activeRange = activeRange;
  ErkIntegrator integ(model, U0, 0.0, o);
  Trace t;
  for (int k = 0; k < steps; ++k) {
    integ.step(1e9);
    t.states.push_back(integ.stateCopy());
    t.ranges.push_back(model.activeRange());
    t.times.push_back(integ.time());
  }
  return t;
}

bool bitwiseEqual(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void checkSame(const Trace& on, const Trace& off, int cells) {
  REQUIRE(on.states.size() == off.states.size());
  int firstDifferent = -1;
  for (std::size_t k = 0; k < on.states.size() && firstDifferent < 0; ++k)
    if (!bitwiseEqual(on.states[k], off.states[k]) || on.times[k] != off.times[k]) firstDifferent = static_cast<int>(k);
  CHECK(firstDifferent == -1);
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
