// Stiff and extreme shallow cases: each either runs clean (finite, h >= 0, volume conserved,
// stops when it should) or is refused with a clear error.
#include <catch2/catch.hpp>

#include "ShallowSupport.hpp"
#include "granflow/shallow/Release.hpp"
#include "granflow/shallow/RunoutSimulation.hpp"
#include "granflow/shallow/ShallowError.hpp"

using namespace granflow;
using namespace granflow::shallow;
using granflow::test::kDeg;

namespace {

struct CleanRun {
  RunoutRecord record;
  double minDepth = 0.0;
  double volumeError = 0.0;
};

CleanRun runClean(const Topography& topo, const flowrule::FrictionLaw& law, const Release& release, int cells,
                  double d, double tEnd, TimeMethod method = TimeMethod::SspRk3, double stopFraction = 1e-6) {
  const Mesh mesh{0.0, topo.length() / cells, cells};
  ModelParameters p;
  p.particleDiameter = d;
  p.velocityEpsilon = 1e-8 * release.maxDepth();
  ShallowModel model(mesh, topo, law, p, {hllFlux, Limiter::Minmod}, Boundary{}, Boundary{});
  TimeOptions t;
  t.method = method;
  t.maxStep = 1.0;
  const auto integ = makeIntegrator(model, releaseState(mesh, release), 0.0, t);
  RunoutOptions o;
  o.endTime = tEnd;
  o.outputInterval = tEnd / 10.0;
  o.coveredDepth = 1e-3 * release.maxDepth();
  o.stopKineticFraction = stopFraction;
  CleanRun r;
  r.record = runRunout(*integ, o, [&](double, const FlowDiagnostics&) {
    for (int i = 0; i < cells; ++i) r.minDepth = std::min(r.minDepth, integ->state()[i]);
  });
  r.volumeError = std::fabs(r.record.final.volume + r.record.final.outflow - r.record.initial.volume) /
                  r.record.initial.volume;
  for (double v : r.record.kineticEnergy) REQUIRE(std::isfinite(v));
  return r;
}

}  // namespace

TEST_CASE("tan(theta) within 1e-3 of mu: held just above, creeping off just below", "[shallow][extreme]") {
  const double theta = 25.0 * kDeg;
  const SlopeToPlane slope(theta, 20.0, 0.0, 0.0);
  // A wide flat-topped box with gentle ends would still slump at its edges; use a long cap
  // whose surface slope (2 h_max / l = 2e-4) is far below the 1e-3 margin.
  const Release cap{Release::Shape::Cap, 4.0 / 3.0 * 1e-3 * 5.0, 10.0, 10.0};
  {
    const flowrule::CoulombFriction held(std::tan(theta) + 1e-3);
    const CleanRun r = runClean(slope, held, cap, 400, 1e-3, 5.0);
    CHECK(r.record.stopReason == "static equilibrium");
    CHECK(r.record.final.front == Approx(r.record.initial.front).epsilon(1e-12));
    CHECK(r.minDepth >= 0.0);
  }
  {
    const flowrule::CoulombFriction slipping(std::tan(theta) - 1e-3);
    const CleanRun r = runClean(slope, slipping, cap, 400, 1e-3, 2.0);
    // Accelerates at g cos(theta) 1e-3: 0.5 * 9.81 * 0.906e-3 * 4 = 0.018 m of travel.
    CHECK(r.record.final.centroid - r.record.initial.centroid == Approx(0.5 * 9.81 * std::cos(theta) * 1e-3 * 4.0).epsilon(0.05));
    CHECK(r.minDepth >= 0.0);
    CHECK(r.volumeError < 1e-13);
  }
}

TEST_CASE("Extreme slopes, sizes and topography run clean", "[shallow][extreme]") {
  const auto& cal = flowrule::embeddedCalibration();
  SECTION("theta near theta2 of AR 1 (37.68 deg), Pouliquen-Forterre") {
    const flowrule::PouliquenForterreFriction pf(cal.at(1.0), 1e-3);
    const SlopeToPlane topo(37.5 * kDeg, 2.0, 0.2, 3.0);
    const CleanRun r = runClean(topo, pf, {Release::Shape::Cap, 1.33e-3, 0.2, 0.2}, 600, 5e-4, 20.0);
    CHECK(r.minDepth >= 0.0);
    CHECK(r.volumeError < 1e-12);
    CHECK(r.record.final.front > r.record.initial.front + 1.0);
  }
  SECTION("AR at both ends of the calibration and d from 0.1 mm to 10 cm") {
    // The same lab-like scene (20 d release, 34 deg) scaled with d.
    for (double ar : {1.0, 3.0})
      for (double d : {1e-4, 1e-2, 0.1}) {
        const flowrule::PouliquenForterreFriction pf(cal.at(ar), 1e-3);
        const SlopeToPlane topo(34.0 * kDeg, 200.0 * d * 20, 20.0 * d * 20, 200.0 * d * 20);
        const double hmax = 20.0 * d;  // 20 d thick
        const Release cap{Release::Shape::Cap, 4.0 / 3.0 * hmax * 10.0 * hmax, 20.0 * hmax, 20.0 * hmax};
        // A Pouliquen-Forterre layer drains towards h_stop(theta) on the slope for a long time:
        // stop when the kinetic energy is 1e-4 of its peak.
        const CleanRun r = runClean(topo, pf, cap, 400, d, 200.0 * std::sqrt(d / 1e-3), TimeMethod::SspRk3, 1e-4);
        INFO("AR " << ar << " d " << d);
        CHECK(r.minDepth >= 0.0);
        CHECK(r.volumeError < 1e-12);
        CHECK(r.record.stopReason != "end time");
      }
  }
  SECTION("tiny and huge releases") {
    const flowrule::CoulombFriction coulomb(0.4);
    const SlopeToPlane topo(35.0 * kDeg, 10.0, 2.0, 20.0);
    const CleanRun tiny = runClean(topo, coulomb, {Release::Shape::Cap, 1e-9, 3.0, 2.0}, 400, 1e-3, 20.0);
    CHECK(tiny.minDepth >= 0.0);
    CHECK(tiny.volumeError < 1e-12);
    CHECK(tiny.record.stopReason != "end time");
    const SlopeToPlane mountain(35.0 * kDeg, 5000.0, 500.0, 10000.0);
    const CleanRun huge = runClean(mountain, coulomb, {Release::Shape::Cap, 1e6, 1000.0, 1500.0}, 400, 1e-3, 2000.0);
    CHECK(huge.minDepth >= 0.0);
    CHECK(huge.volumeError < 1e-12);
    CHECK(huge.record.stopReason != "end time");
  }
  SECTION("a kink from 40 deg to the flat (no transition)") {
    const flowrule::CoulombFriction coulomb(0.45);
    const SlopeToPlane kink(40.0 * kDeg, 3.0, 0.0, 6.0);
    const CleanRun r = runClean(kink, coulomb, {Release::Shape::Cap, 0.05, 1.0, 1.0}, 600, 1e-3, 30.0);
    CHECK(r.minDepth >= 0.0);
    CHECK(r.volumeError < 1e-12);
    CHECK(r.record.stopReason != "end time");
    CHECK(r.record.final.front > kink.planeStart());
  }
  SECTION("10^4 cells (smoke size of the 10^5-cell benchmark)") {
    const flowrule::CoulombFriction coulomb(0.45);
    const SlopeToPlane topo(35.0 * kDeg, 3.0, 0.5, 4.0);
    const CleanRun r = runClean(topo, coulomb, {Release::Shape::Cap, 0.02, 0.5, 0.6}, 10000, 1e-3, 0.2);
    CHECK(r.minDepth >= 0.0);
    CHECK(r.volumeError < 1e-12);
  }
}

TEST_CASE("Regularised methods creep where the projection holds", "[shallow][extreme]") {
  const double theta = 20.0 * kDeg;
  const SlopeToPlane slope(theta, 20.0, 0.0, 0.0);
  const flowrule::CoulombFriction coulomb(std::tan(30.0 * kDeg));
  const Release cap{Release::Shape::Cap, 4.0 / 3.0 * 0.05 * 2.0, 10.0, 4.0};
  const CleanRun held = runClean(slope, coulomb, cap, 200, 1e-3, 2.0);
  CHECK(held.record.final.centroid == held.record.initial.centroid);
  const CleanRun imex = runClean(slope, coulomb, cap, 200, 1e-3, 2.0, TimeMethod::Imex);
  const double creep = imex.record.final.centroid - imex.record.initial.centroid;
  INFO("IMEX creep of the centroid over 2 s: " << creep << " m");
  CHECK(creep > 0.0);       // it moves although friction could hold it ...
  CHECK(creep < 2.0 * 1e-3 * 2.0);  // ... at speeds of order the regularisation velocity (1 mm/s)
}

TEST_CASE("Refused inputs name the problem", "[shallow][extreme]") {
  const SlopeToPlane topo(30.0 * kDeg, 2.0, 0.0, 1.0);
  const Mesh mesh{0.0, topo.length() / 100, 100};
  CHECK_THROWS_WITH(releaseState(mesh, {Release::Shape::Cap, 1.0, 2.9, 1.0}), Catch::Contains("beyond the topography"));
  CHECK_THROWS_AS(SlopeToPlane(95.0 * kDeg, 1.0, 0.0, 1.0), ShallowError);
  const flowrule::CoulombFriction coulomb(0.4);
  ShallowModel model(mesh, topo, coulomb, ModelParameters{}, SpatialScheme{}, Boundary{}, Boundary{});
  TimeOptions bad;
  bad.cfl = 1.5;
  CHECK_THROWS_WITH(makeIntegrator(model, releaseState(mesh, {Release::Shape::Cap, 0.1, 1.0, 1.0}), 0.0, bad),
                    Catch::Contains("CFL number must be in (0, 1]"));
  CHECK_THROWS_WITH(parseTimeMethod("rk45"), Catch::Contains("allowed: ssprk3"));
}
