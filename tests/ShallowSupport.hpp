#pragma once
// Helpers for the shallow-solver tests: run a model to a time, analytic references.
#include <cmath>
#include <numbers>
#include <vector>

#include "granflow/shallow/Diagnostics.hpp"
#include "granflow/shallow/Integrator.hpp"

namespace granflow::test {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kG = 9.81;

/// Steps to tEnd; calls check(integrator) after every step. Returns the step count.
template <class Check>
long runTo(shallow::ErkIntegrator& integ, double tEnd, Check check) {
  long n = 0;
  while (integ.time() < tEnd - 1e-12) {
    integ.step(tEnd);
    ++n;
    check(integ);
  }
  return n;
}

/// Mangeney et al. (2000) dam break with Coulomb friction delta on a slope theta (K = alpha = 1).
inline double mangeneyDepth(double s, double t, double theta, double delta, double h0, double x0) {
  const double m = kG * (std::sin(theta) - std::cos(theta) * std::tan(delta));
  const double c0 = std::sqrt(kG * h0 * std::cos(theta));
  const double xA = x0 + 0.5 * m * t * t - c0 * t, xB = x0 + 0.5 * m * t * t + 2.0 * c0 * t;
  if (s <= xA) return h0;
  if (s > xB) return 0.0;
  const double a = 2.0 * c0 - (s - x0) / t + 0.5 * m * t;
  return a * a / (9.0 * kG * std::cos(theta));
}

}  // namespace granflow::test
