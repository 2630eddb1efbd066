#pragma once
// The exact solution the 2-D solver is tested and benchmarked against (docs/shallow-2d.md): a
// frictionless (or uniformly sliding) elliptic paraboloid cap on an inclined plane,
//   h = (2V / pi a b)(1 - xi^2 - eta^2),  xi = (s - s_c)/a,  eta = (y - y_c)/b  (bed coordinates),
// stays a paraboloid with s_c'' = accel (g sin(theta), or g (sin - mu cos) with Coulomb friction
// of one direction) and
//   a'' = 4 K g V cos(theta) / (pi a^2 b),   b'' = 4 K g V cos(theta) / (pi a b^2)
// (alpha = 1, K constant). Its semi-axes are sqrt(6) times the standard deviations of h.
#include "granflow/flowrule/FrictionLaw.hpp"
#include "granflow/shallow/Integrator.hpp"

namespace granflow::shallow {

struct EllipticCapState {
  double sc = 0.0, vs = 0.0;  ///< centre along the slope (m) and its speed (m/s)
  double a = 1.0, va = 0.0;   ///< semi-axis along the slope and its rate
  double b = 1.0, vb = 0.0;   ///< semi-axis across
};

/// RK4 on the ODEs from `start` over time t (4000 steps).
EllipticCapState evolveEllipticCap(EllipticCapState start, double accel, double K, double g, double volume,
                                   double theta, double t);

class ShallowModel2D;
struct SurfaceFrame;

/// Volume-weighted moments of the mass in a plane's bed coordinates (s = xi / cos(theta) down
/// the fall line, eta across): h dA_bed = H dA_horizontal is the weight.
struct PlaneMoments {
  double volume = 0.0;  ///< sum H dA, m^3
  double s = 0.0, eta = 0.0, varS = 0.0, varEta = 0.0;
};
PlaneMoments planeMoments(const ShallowModel2D& model, const double* U, const SurfaceFrame& frame, double theta);

/// The cap of the tests and the benchmark: a = 1 m, b = 0.7 m, V = 0.5 m^3 at s = 0 on a 30 deg
/// plane, the fall line at `azimuthDeg` to the grid, started at downslope speed u0 (m/s), run
/// to time t on square cells of dx, on a grid around its path.
struct EllipticCapCase {
  double dx = 0.05, azimuthDeg = 0.0, u0 = 0.0, t = 0.8;
  double mu = 0.0;  ///< Coulomb friction (0: none)
  TimeMethod method = TimeMethod::SspRk3;
  int threads = 1;
};

struct EllipticCapErrors {
  double centre = 0.0;  ///< |s_c - ODE| / travel
  double a = 0.0, b = 0.0;  ///< semi-axes, signed: numerical / ODE - 1
  double travel = 0.0;      ///< the ODE centre's travel, m
  long steps = 0, cells = 0;
};

EllipticCapErrors runEllipticCap(const EllipticCapCase& c);

}  // namespace granflow::shallow
