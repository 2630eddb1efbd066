#pragma once
// Steady-state test for a chute flow (docs/physics.md §2: the approach to steady state is slow;
// a short window looks flat long before the end). Over the trailing window W of a sampled
// series y(t), fit y = a + b t by least squares; the change over the window is b W. The
// series is steady when |b| W <= tolerance * |mean| and |b| W is within 2 standard errors of
// zero or below tolerance / 4 * |mean| (noise alone must not make a drift look steady, and a
// noisy flat series must not look drifting).
#include <vector>

namespace granflow::dem {

struct TrendEstimate {
  double mean = 0.0;
  double change = 0.0;     ///< b W, the fitted change over the window
  double changeErr = 0.0;  ///< its standard error (from the residuals, samples treated as independent)
  int samples = 0;
};

/// Linear trend of the samples with t >= t.back() - window.
TrendEstimate trailingTrend(const std::vector<double>& t, const std::vector<double>& y, double window);

/// The criterion above for one series.
bool isSteady(const TrendEstimate& e, double tolerance);

}  // namespace granflow::dem
