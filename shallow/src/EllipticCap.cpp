#include "granflow/shallow/EllipticCap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "granflow/shallow/Integrator2D.hpp"

namespace granflow::shallow {

EllipticCapState evolveEllipticCap(EllipticCapState y, double accel, double K, double g, double V, double theta,
                                   double t) {
  const int n = 4000;
  const double dt = t / n;
  const double k = 4.0 * K * g * V * std::cos(theta) / M_PI;
  auto f = [&](const EllipticCapState& s) {
    return EllipticCapState{s.vs, accel, s.va, k / (s.a * s.a * s.b), s.vb, k / (s.a * s.b * s.b)};
  };
  auto add = [](const EllipticCapState& s, const EllipticCapState& d, double h) {
    return EllipticCapState{s.sc + h * d.sc, s.vs + h * d.vs, s.a + h * d.a, s.va + h * d.va, s.b + h * d.b, s.vb + h * d.vb};
  };
  for (int i = 0; i < n; ++i) {
    const EllipticCapState k1 = f(y), k2 = f(add(y, k1, 0.5 * dt)), k3 = f(add(y, k2, 0.5 * dt)), k4 = f(add(y, k3, dt));
    y = add(y, k1, dt / 6.0);
    y = add(y, k2, dt / 3.0);
    y = add(y, k3, dt / 3.0);
    y = add(y, k4, dt / 6.0);
  }
  return y;
}

PlaneMoments planeMoments(const ShallowModel2D& model, const double* U, const SurfaceFrame& frame, double theta) {
  const Grid2D& g = model.grid();
  double w = 0.0, ws = 0.0, wss = 0.0, we = 0.0, wee = 0.0;
  model.forEachCell(U, [&](const CellState& c) {
    if (!(c.H > 0.0)) return;
    const double x = g.xc(c.i), y = g.yc(c.j);
    const double s = frame.xi(x, y) / std::cos(theta), e = frame.eta(x, y);
    w += c.H;
    ws += c.H * s;
    wss += c.H * s * s;
    we += c.H * e;
    wee += c.H * e * e;
  });
  PlaneMoments m;
  m.volume = w * g.dx * g.dy;
  m.s = ws / w;
  m.eta = we / w;
  m.varS = wss / w - m.s * m.s;
  m.varEta = wee / w - m.eta * m.eta;
  return m;
}

EllipticCapErrors runEllipticCap(const EllipticCapCase& cc) {
  const double theta = 30.0 * M_PI / 180.0, a0 = 1.0, b0 = 0.7, V = 0.5, g = 9.81;
  const SurfaceFrame frame{cc.azimuthDeg * M_PI / 180.0, 0.0, 0.0};
  const InclinedPlaneSurface plane(theta, std::numeric_limits<double>::infinity(), 0.0, frame);
  const double c = std::cos(theta);
  const double travel = cc.u0 * cc.t + 0.5 * g * std::sin(theta) * cc.t * cc.t;
  const double reach = (travel + 3.5) * c, half = 3.0;
  const double cornersXi[4] = {-1.6, reach, reach, -1.6}, cornersEta[4] = {-half, -half, half, half};
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (int k = 0; k < 4; ++k) {
    x0 = std::min(x0, frame.x(cornersXi[k], cornersEta[k]));
    x1 = std::max(x1, frame.x(cornersXi[k], cornersEta[k]));
    y0 = std::min(y0, frame.y(cornersXi[k], cornersEta[k]));
    y1 = std::max(y1, frame.y(cornersXi[k], cornersEta[k]));
  }
  const Grid2D grid{x0, y0, cc.dx, cc.dx, static_cast<int>(std::ceil((x1 - x0) / cc.dx)),
                    static_cast<int>(std::ceil((y1 - y0) / cc.dx))};
  const flowrule::CoulombFriction law(cc.mu);
  ShallowModel2D model(grid, plane, law, ModelParameters{}, {hllFlux, Limiter::Minmod});
  const double hmax = 2.0 * V / (M_PI * a0 * b0);
  const std::size_t n = static_cast<std::size_t>(grid.cells());
  std::vector<double> h0(n, 0.0), ux, uy;
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) {
      const double s = frame.xi(grid.xc(i), grid.yc(j)) / c, e = frame.eta(grid.xc(i), grid.yc(j));
      const double r = (s / a0) * (s / a0) + (e / b0) * (e / b0);
      h0[static_cast<std::size_t>(grid.index(i, j))] = r < 1.0 ? hmax * (1.0 - r) : 0.0;
    }
  if (cc.u0 != 0.0) {
    // A bed speed u0 down the fall line is a horizontal speed u0 cos(theta) along it.
    ux.assign(n, cc.u0 * c * std::cos(frame.azimuth));
    uy.assign(n, cc.u0 * c * std::sin(frame.azimuth));
  }
  const std::vector<double> U0 = model.initialState(h0, ux, uy);
  const PlaneMoments m0 = planeMoments(model, U0.data(), frame, theta);
  TimeOptions opt;
  opt.method = cc.method;
  ErkIntegrator2D integ(model, U0, 0.0, opt, cc.threads);
  while (integ.time() < cc.t - 1e-12) integ.step(cc.t);
  const PlaneMoments m1 = planeMoments(model, integ.state(), frame, theta);
  const double accel = g * (std::sin(theta) - cc.mu * std::cos(theta));
  // The ODE starts from the discrete cap's own moments (a = sqrt(6 var)).
  const EllipticCapState y = evolveEllipticCap({m0.s, cc.u0, std::sqrt(6.0 * m0.varS), 0.0, std::sqrt(6.0 * m0.varEta), 0.0},
                                               accel, 1.0, g, V, theta, cc.t);
  EllipticCapErrors e;
  e.travel = y.sc - m0.s;
  e.centre = std::fabs(m1.s - y.sc) / e.travel;
  e.a = std::sqrt(6.0 * m1.varS) / y.a - 1.0;
  e.b = std::sqrt(6.0 * m1.varEta) / y.b - 1.0;
  e.steps = integ.statistics().steps;
  e.cells = static_cast<long>(grid.cells());
  return e;
}

}  // namespace granflow::shallow
