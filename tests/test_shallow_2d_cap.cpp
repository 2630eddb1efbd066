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

using namespace granflow;
using namespace granflow::shallow;
using granflow::test::kDeg;
using granflow::test::kG;

namespace {

struct CapOde {
  double xc, vx, a, va, b, vb;
};

// RK4 on (x_c, a, b) from rest of the spreading (a', b' = 0).
CapOde capOde(CapOde y, double accel, double V, double theta, double t) {
  const int n = 4000;
  const double dt = t / n;
  auto f = [&](const CapOde& s) {
    const double k = 4.0 * kG * V * std::cos(theta) / M_PI;
    return CapOde{s.vx, accel, s.va, k / (s.a * s.a * s.b), s.vb, k / (s.a * s.b * s.b)};
  };
  auto add = [](const CapOde& s, const CapOde& d, double h) {
    return CapOde{s.xc + h * d.xc, s.vx + h * d.vx, s.a + h * d.a, s.va + h * d.va, s.b + h * d.b, s.vb + h * d.vb};
  };
  for (int k = 0; k < n; ++k) {
    const CapOde k1 = f(y), k2 = f(add(y, k1, 0.5 * dt)), k3 = f(add(y, k2, 0.5 * dt)), k4 = f(add(y, k3, dt));
    y = add(y, CapOde{k1.xc + 2 * k2.xc + 2 * k3.xc + k4.xc, k1.vx + 2 * k2.vx + 2 * k3.vx + k4.vx,
                      k1.a + 2 * k2.a + 2 * k3.a + k4.a, k1.va + 2 * k2.va + 2 * k3.va + k4.va,
                      k1.b + 2 * k2.b + 2 * k3.b + k4.b, k1.vb + 2 * k2.vb + 2 * k3.vb + k4.vb},
            dt / 6.0);
  }
  return y;
}

struct CapErrors {
  double centre, a, b;  // relative errors (a, b signed: numerical / ODE - 1)
  double travel;        // s_c(t) - s_c(0), m
};

// The cap (semi-axes a0 along, b0 across, volume V, bed coordinates) at s = 0 on a plane of
// slope theta, fall line at `azimuth` to the grid, started at downslope speed u0, run to t.
CapErrors runCap(double dx, double azimuthDeg, const flowrule::FrictionLaw& law, double mu, double u0, double t) {
  const double theta = 30.0 * kDeg, a0 = 1.0, b0 = 0.7, V = 0.5;
  const SurfaceFrame frame{azimuthDeg * kDeg, 0.0, 0.0};
  const InclinedPlaneSurface plane(theta, std::numeric_limits<double>::infinity(), 0.0, frame);
  const double c = std::cos(theta);
  // A grid around the path: the fall line runs from the origin along the azimuth.
  const double travel = u0 * t + 0.5 * kG * std::sin(theta) * t * t;
  const double reach = (travel + 3.5) * c, half = 3.0;
  std::array<double, 4> xs{}, ys{};
  const double cornersXi[4] = {-1.6, reach, reach, -1.6}, cornersEta[4] = {-half, -half, half, half};
  for (int k = 0; k < 4; ++k) {
    xs[static_cast<std::size_t>(k)] = frame.x(cornersXi[k], cornersEta[k]);
    ys[static_cast<std::size_t>(k)] = frame.y(cornersXi[k], cornersEta[k]);
  }
  const double x0 = *std::min_element(xs.begin(), xs.end()), x1 = *std::max_element(xs.begin(), xs.end());
  const double y0 = *std::min_element(ys.begin(), ys.end()), y1 = *std::max_element(ys.begin(), ys.end());
  const Grid2D grid{x0, y0, dx, dx, static_cast<int>(std::ceil((x1 - x0) / dx)), static_cast<int>(std::ceil((y1 - y0) / dx))};
  ModelParameters params;
  params.curvature = false;
  ShallowModel2D model(grid, plane, law, params, {hllFlux, Limiter::Minmod});
  const double hmax = 2.0 * V / (M_PI * a0 * b0);
  auto shape = [&](double x, double y) {
    const double s = frame.xi(x, y) / c, e = frame.eta(x, y);
    const double r = (s / a0) * (s / a0) + (e / b0) * (e / b0);
    return r < 1.0 ? hmax * (1.0 - r) : 0.0;
  };
  const std::vector<double> h0 = test::sampleField(grid, shape);
  std::vector<double> ux, uy;
  if (u0 != 0.0) {
    // Horizontal velocity of a bed speed u0 down the fall line: u0 cos(theta) along it.
    ux.assign(h0.size(), u0 * c * std::cos(frame.azimuth));
    uy.assign(h0.size(), u0 * c * std::sin(frame.azimuth));
  }
  const std::vector<double> U0 = model.initialState(h0, ux, uy);
  const test::BedMoments m0 = test::bedMoments(model, U0.data(), frame, theta);
  TimeOptions opt;
  ErkIntegrator2D integ(model, U0, 0.0, opt);
  while (integ.time() < t - 1e-12) integ.step(t);
  const test::BedMoments m1 = test::bedMoments(model, integ.state(), frame, theta);
  const double accel = kG * (std::sin(theta) - mu * std::cos(theta));
  // The ODE starts from the discrete cap's own moments (a = sqrt(6 var)).
  const CapOde y = capOde({m0.s, u0, std::sqrt(6.0 * m0.varS), 0.0, std::sqrt(6.0 * m0.varEta), 0.0}, accel, V, theta, t);
  CapErrors e;
  e.travel = y.xc - m0.s;
  e.centre = std::fabs(m1.s - y.xc) / e.travel;
  e.a = std::sqrt(6.0 * m1.varS) / y.a - 1.0;
  e.b = std::sqrt(6.0 * m1.varEta) / y.b - 1.0;
  return e;
}

}  // namespace

TEST_CASE("The frictionless elliptic cap follows its ODEs, errors falling with the mesh", "[shallow][2d][cap]") {
  const flowrule::CoulombFriction none(0.0);
  const CapErrors coarse = runCap(0.1, 0.0, none, 0.0, 0.0, 0.8);
  const CapErrors fine = runCap(0.05, 0.0, none, 0.0, 0.0, 0.8);
  CAPTURE(coarse.centre, coarse.a, coarse.b, fine.centre, fine.a, fine.b);
  CHECK(fine.centre < 2e-3);
  CHECK(std::fabs(fine.a) < 1e-2);
  CHECK(std::fabs(fine.b) < 1e-2);
  CHECK(std::fabs(fine.a) < std::fabs(coarse.a));
  CHECK(std::fabs(fine.b) < std::fabs(coarse.b));
}

TEST_CASE("The elliptic cap with its fall line 30 deg off the grid axes", "[shallow][2d][cap]") {
  const flowrule::CoulombFriction none(0.0);
  const CapErrors e = runCap(0.05, 30.0, none, 0.0, 0.0, 0.8);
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
  const flowrule::CoulombFriction coulomb(mu), none(0.0);
  const CapErrors e = runCap(0.05, 0.0, coulomb, mu, 20.0, 0.5);
  const CapErrors f = runCap(0.05, 0.0, none, 0.0, 20.0, 0.5);
  CAPTURE(e.centre, e.a, e.b, e.travel, f.a, f.b);
  CHECK(e.centre < 2e-3);
  CHECK(std::fabs(e.a - f.a) < 2e-2);
  CHECK(std::fabs(e.b - f.b) < 2e-2);
}
