// The shallow solver against analytic solutions: Mangeney et al. (2000) dam break and the
// Savage-Hutter (1989) parabolic cap.
#include <catch2/catch.hpp>

#include "ShallowSupport.hpp"
#include "granflow/shallow/Release.hpp"

using namespace granflow;
using namespace granflow::shallow;
using granflow::test::kDeg;
using granflow::test::kG;

namespace {

double damBreakL1(int cells, Limiter limiter, RiemannSolver flux) {
  const double theta = 35.0 * kDeg, delta = 25.0 * kDeg, h0 = 1.0, x0 = 0.0, tEnd = 1.0;
  const double m = kG * (std::sin(theta) - std::cos(theta) * std::tan(delta));
  const SlopeToPlane slope(theta, 1e4, 0.0, 0.0);
  const flowrule::CoulombFriction coulomb(std::tan(delta));
  const Mesh mesh{-6.0, 18.0 / cells, cells};
  Boundary inflow{BoundaryKind::Inflow, [=](double t, double& h, double& q) { h = h0; q = h0 * m * t; }};
  ModelParameters p;
  ShallowModel model(mesh, slope, coulomb, p, {flux, limiter}, inflow, Boundary{});
  std::vector<double> U(static_cast<std::size_t>(model.size()), 0.0);
  for (int i = 0; i < cells; ++i) U[static_cast<std::size_t>(i)] = mesh.center(i) < x0 ? h0 : 0.0;
  ErkIntegrator integ(model, U, 0.0, TimeMethod::SspRk3, 0.45, 1.0);
  bool positive = true;
  granflow::test::runTo(integ, tEnd, [&](const ErkIntegrator& it) {
    for (int i = 0; i < cells; ++i) positive = positive && it.state()[i] >= 0.0;
  });
  REQUIRE(positive);
  double l1 = 0.0;
  for (int i = 0; i < cells; ++i)
    l1 += std::fabs(integ.state()[i] - granflow::test::mangeneyDepth(mesh.center(i), tEnd, theta, delta, h0, x0)) * mesh.ds;
  return l1;
}

}  // namespace

TEST_CASE("Mangeney dam break: L1 error of h falls with the mesh", "[shallow][analytic]") {
  for (const auto limiter : {Limiter::Minmod, Limiter::VanLeer}) {
    const double e1 = damBreakL1(180, limiter, hllFlux);
    const double e2 = damBreakL1(360, limiter, hllFlux);
    const double e3 = damBreakL1(720, limiter, hllFlux);
    const double rate = std::log2(e2 / e3);
    INFO("L1 errors " << e1 << " " << e2 << " " << e3 << " rate " << rate);
    CHECK(e2 < e1);
    CHECK(e3 < e2);
    // The solution has kinks (rarefaction tail, dry front): the expected L1 rate of a
    // second-order limited scheme is between 2/3 and 1 there.
    CHECK(rate > 0.65);
    CHECK(e3 < 0.02);  // m^2 over an 18 m domain holding ~7 m^2
  }
  const double r1 = damBreakL1(180, Limiter::Minmod, rusanovFlux), r2 = damBreakL1(360, Limiter::Minmod, rusanovFlux);
  CHECK(std::log2(r1 / r2) > 0.65);
}

TEST_CASE("Savage-Hutter parabolic cap: centre and half-length follow the ODEs", "[shallow][analytic]") {
  const double theta = 40.0 * kDeg, delta = 20.0 * kDeg, V = 1.0, l0 = 2.0, xc0 = 5.0, tEnd = 1.0;
  const SlopeToPlane slope(theta, 1e4, 0.0, 0.0);
  const flowrule::CoulombFriction coulomb(std::tan(delta));
  const Mesh mesh{0.0, 0.025, 1200};
  ShallowModel model(mesh, slope, coulomb, ModelParameters{}, {hllFlux, Limiter::VanLeer}, Boundary{}, Boundary{});
  Release cap{Release::Shape::Cap, V, xc0, 2.0 * l0};
  ErkIntegrator integ(model, releaseState(mesh, cap), 0.0, TimeMethod::SspRk3, 0.45, 1.0);
  granflow::test::runTo(integ, tEnd, [](const ErkIntegrator&) {});
  // Reference: x_c'' = g (sin - tan(delta) cos), l'' = 3/2 K g cos V / l^2, by RK4.
  const double a = kG * (std::sin(theta) - std::tan(delta) * std::cos(theta));
  double l = l0, ld = 0.0;
  const int nsub = 100000;
  const double dt = tEnd / nsub;
  auto acc = [&](double ll) { return 1.5 * kG * std::cos(theta) * V / (ll * ll); };
  for (int k = 0; k < nsub; ++k) {
    const double k1l = ld, k1v = acc(l);
    const double k2l = ld + 0.5 * dt * k1v, k2v = acc(l + 0.5 * dt * k1l);
    const double k3l = ld + 0.5 * dt * k2v, k3v = acc(l + 0.5 * dt * k2l);
    const double k4l = ld + dt * k3v, k4v = acc(l + dt * k3l);
    l += dt / 6.0 * (k1l + 2 * k2l + 2 * k3l + k4l);
    ld += dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  const double xc = xc0 + 0.5 * a * tEnd * tEnd;
  const FlowDiagnostics d = diagnose(model, integ.state(), 0.0);
  double var = 0.0;
  for (int i = 0; i < mesh.cells; ++i) var += integ.state()[i] * std::pow(mesh.center(i) - d.centroid, 2) * mesh.ds;
  const double lNum = std::sqrt(5.0 * var / d.volume);  // <(s - x_c)^2> = l^2/5 for the cap
  INFO("x_c " << d.centroid << " vs " << xc << ", l " << lNum << " vs " << l);
  CHECK(d.centroid == Approx(xc).epsilon(0.002));
  CHECK(lNum == Approx(l).epsilon(0.01));
  CHECK(d.volume == Approx(V).epsilon(1e-12));
}

TEST_CASE("Volume is conserved to round-off and h stays >= 0", "[shallow][conservation]") {
  const SlopeToPlane topo(30.0 * kDeg, 10.0, 2.0, 10.0);
  const flowrule::CoulombFriction coulomb(0.3);
  const Mesh mesh{0.0, topo.length() / 400, 400};
  ShallowModel model(mesh, topo, coulomb, ModelParameters{}, {hllFlux, Limiter::Minmod},
                     Boundary{BoundaryKind::Wall, {}}, Boundary{BoundaryKind::Wall, {}});
  Release cap{Release::Shape::Cap, 2.0, 4.0, 4.0};
  ErkIntegrator integ(model, releaseState(mesh, cap), 0.0, TimeMethod::SspRk3, 0.45, 1.0);
  double minH = 0.0, maxDrift = 0.0;
  const long steps = granflow::test::runTo(integ, 6.0, [&](const ErkIntegrator& it) {
    const FlowDiagnostics d = diagnose(model, it.state(), 0.0);
    maxDrift = std::max(maxDrift, std::fabs(d.volume - 2.0) / 2.0);
    for (int i = 0; i < mesh.cells; ++i) minH = std::min(minH, it.state()[i]);
  });
  CHECK(steps > 100);
  CHECK(minH >= 0.0);
  CHECK(maxDrift < 1e-13);
}
