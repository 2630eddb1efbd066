// Rest states and starting/stopping: friction-held piles, steady uniform flow of Eq. 7,
// release below and above the start friction.
#include <catch2/catch.hpp>

#include "ShallowSupport.hpp"
#include "granflow/shallow/Release.hpp"

using namespace granflow;
using namespace granflow::shallow;
using granflow::test::kDeg;
using granflow::test::kG;

namespace {
// A triangular pile: rising at `rise` from s = 2, falling at `fall` (> 0) to zero.
std::vector<double> trianglePile(const Mesh& mesh, double rise, double fall, double peak) {
  std::vector<double> U(static_cast<std::size_t>(2 * mesh.cells + 1), 0.0);
  const double s0 = 2.0, sp = s0 + peak / rise, s1 = sp + peak / fall;
  for (int i = 0; i < mesh.cells; ++i) {
    const double s = mesh.center(i);
    double h = 0.0;
    if (s > s0 && s <= sp) h = rise * (s - s0);
    if (s > sp && s < s1) h = fall * (s1 - s);
    U[static_cast<std::size_t>(i)] = h;
  }
  return U;
}
}  // namespace

TEST_CASE("A pile held by friction keeps its shape exactly", "[shallow][rest]") {
  const SlopeToPlane slope(20.0 * kDeg, 1e3, 0.0, 0.0);
  const flowrule::CoulombFriction coulomb(std::tan(30.0 * kDeg));
  const Mesh mesh{0.0, 0.1, 200};
  for (const auto flux : {hllFlux, rusanovFlux}) {
    ShallowModel model(mesh, slope, coulomb, ModelParameters{}, {flux, Limiter::Minmod}, Boundary{}, Boundary{});
    // |tan 20 - dh/ds| <= tan 30 on both flanks: rise 0.5 (0.14), fall 0.2 (0.56).
    const std::vector<double> U0 = trianglePile(mesh, 0.5, 0.2, 2.0);
    ErkIntegrator integ(model, U0, 0.0, TimeMethod::SspRk3, 0.45, 1.0);
    double maxDiff = 0.0;
    for (int k = 0; k < 10000; ++k) {
      integ.step(1e9);
      for (int i = 0; i < mesh.cells; ++i) maxDiff = std::max(maxDiff, std::fabs(integ.state()[i] - U0[static_cast<std::size_t>(i)]));
    }
    CHECK(maxDiff < 1e-10);
    CHECK(diagnose(model, integ.state(), 0.0).allAtRest);
  }
}

TEST_CASE("A pile steeper than friction can hold collapses", "[shallow][rest]") {
  const SlopeToPlane slope(20.0 * kDeg, 1e3, 0.0, 0.0);
  const flowrule::CoulombFriction coulomb(std::tan(30.0 * kDeg));
  const Mesh mesh{0.0, 0.1, 200};
  ShallowModel model(mesh, slope, coulomb, ModelParameters{}, {hllFlux, Limiter::Minmod}, Boundary{}, Boundary{});
  const std::vector<double> U0 = trianglePile(mesh, 0.5, 0.5, 2.0);  // front: |0.36 + 0.5| > 0.58
  ErkIntegrator integ(model, U0, 0.0, TimeMethod::SspRk3, 0.45, 1.0);
  granflow::test::runTo(integ, 1.0, [](const ErkIntegrator&) {});
  const auto d0 = diagnose(model, U0.data(), 1e-6), d1 = diagnose(model, integ.state(), 1e-6);
  CHECK(d1.front > d0.front + 0.3);
}

TEST_CASE("Steady uniform flow of Eq. 7 is preserved and a perturbed one relaxes as the ODE", "[shallow][rest]") {
  const double theta = 25.0 * kDeg, d = 1e-3, hd = 20.0;
  flowrule::FlowRuleOptions rows;
  rows.betaSource = flowrule::BetaSource::Rows;
  const flowrule::FlowRuleFriction eq7(flowrule::embeddedCalibration().at(1.0, rows));
  const double hstop = eq7.rule().hstop(25.0);
  CHECK(hstop == Approx(4.42).margin(0.01));
  const double fr0 = eq7.rule().beta() * hd / hstop;
  CHECK(fr0 == Approx(0.219 * 20.0 / 4.42).epsilon(0.003));
  const double h = hd * d, u0 = fr0 * std::sqrt(kG * h);
  const SlopeToPlane slope(theta, 1e3, 0.0, 0.0);
  ModelParameters p;
  p.particleDiameter = d;
  const Mesh mesh{0.0, 0.02, 50};
  const Boundary periodic{BoundaryKind::Periodic, {}};
  for (const double factor : {1.0, 1.3}) {
    ShallowModel model(mesh, slope, eq7, p, {hllFlux, Limiter::Minmod}, periodic, periodic);
    std::vector<double> U(static_cast<std::size_t>(model.size()), 0.0);
    for (int i = 0; i < mesh.cells; ++i) {
      U[static_cast<std::size_t>(i)] = h;
      U[static_cast<std::size_t>(mesh.cells + i)] = h * factor * u0;
    }
    ErkIntegrator integ(model, U, 0.0, TimeMethod::SspRk3, 0.45, 1e-3);
    // Reference: du/dt = g cos(theta) (tan(theta) - mu_b(h, u/sqrt(gh))), by RK4.
    auto f = [&](double u) { return kG * std::cos(theta) * (std::tan(theta) - eq7.mu({hd, u / std::sqrt(kG * h), std::cos(theta)})); };
    double uRef = factor * u0, t = 0.0;
    for (const double tCheck : {0.3, 0.6, 1.2}) {
      granflow::test::runTo(integ, tCheck, [](const ErkIntegrator&) {});
      while (t < tCheck - 1e-12) {
        const double dt = std::min(1e-4, tCheck - t);
        const double k1 = f(uRef), k2 = f(uRef + 0.5 * dt * k1), k3 = f(uRef + 0.5 * dt * k2), k4 = f(uRef + dt * k3);
        uRef += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
        t += dt;
      }
      for (int i = 0; i < mesh.cells; ++i) REQUIRE(integ.state()[i] == Approx(h).epsilon(1e-12));
      const double u = integ.state()[mesh.cells + 7] / h;
      if (factor == 1.0) {
        CHECK(std::fabs(u - u0) < 1e-10 * u0);
      } else {
        INFO("t " << tCheck << " u " << u << " ODE " << uRef << " u0 " << u0);
        CHECK(std::fabs(u - uRef) < 0.01 * (factor - 1.0) * u0);
        CHECK(u < factor * u0);
      }
    }
  }
}

TEST_CASE("Below its start friction a release does not move, above it flows, stops and stays stopped", "[shallow][rest]") {
  const double d = 1e-3;
  const flowrule::PouliquenForterreFriction pf(flowrule::embeddedCalibration().at(1.0), 1e-3);
  ModelParameters p;
  p.particleDiameter = d;
  const double hmax = 10.0 * d, l = 1.0;
  Release cap{Release::Shape::Cap, 4.0 / 3.0 * hmax * l, 1.5, 2.0 * l};
  // mu_start(10 d) = 0.4355 and the cap's surface slope is 0.02: at 21 deg tan + 0.02 = 0.404.
  CHECK(pf.muStatic(10.0) == Approx(0.4355).epsilon(0.002));
  {
    const SlopeToPlane slope(21.0 * kDeg, 1e3, 0.0, 0.0);
    const Mesh mesh{0.0, 0.01, 400};
    ShallowModel model(mesh, slope, pf, p, {hllFlux, Limiter::Minmod}, Boundary{}, Boundary{});
    const auto U0 = releaseState(mesh, cap);
    ErkIntegrator integ(model, U0, 0.0, TimeMethod::SspRk3, 0.45, 0.01);
    granflow::test::runTo(integ, 2.0, [](const ErkIntegrator&) {});
    for (int i = 0; i < mesh.cells; ++i) REQUIRE(integ.state()[i] == U0[static_cast<std::size_t>(i)]);
    CHECK(diagnose(model, integ.state(), 0.0).allAtRest);
  }
  {
    const SlopeToPlane topo(30.0 * kDeg, 3.0, 0.5, 6.0);
    const Mesh mesh{0.0, topo.length() / 800, 800};
    ShallowModel model(mesh, topo, pf, p, {hllFlux, Limiter::Minmod}, Boundary{}, Boundary{});
    ErkIntegrator integ(model, releaseState(mesh, cap), 0.0, TimeMethod::SspRk3, 0.45, 0.01);
    double tRest = -1.0, peakKE = 0.0;
    while (integ.time() < 30.0 && tRest < 0.0) {
      integ.step(30.0);
      const auto dg = diagnose(model, integ.state(), 0.0);
      peakKE = std::max(peakKE, dg.kineticEnergy);
      if (dg.staticEquilibrium) tRest = integ.time();
    }
    REQUIRE(tRest > 0.0);
    CHECK(peakKE > 0.0);
    const auto atRest = integ.stateCopy();
    const auto dRest = diagnose(model, atRest.data(), 1e-6);
    CHECK(dRest.front > topo.planeStart());        // it reached the runout plane
    CHECK(dRest.front < topo.length() - 0.1);      // and stopped on it
    CHECK(dRest.volume == Approx(cap.volume).epsilon(1e-12));
    for (int k = 0; k < 2000; ++k) integ.step(1e9);
    for (int i = 0; i < model.size(); ++i) REQUIRE(integ.state()[i] == atRest[static_cast<std::size_t>(i)]);
  }
}
