#pragma once
// Distribution functions needed for honest error bars: Student-t quantiles turn a standard
// error into a confidence interval when the residual variance is estimated from few points.

namespace granflow::flowrule {

/// Regularised incomplete beta function I_x(a, b), for a, b > 0 and 0 <= x <= 1.
double regularizedIncompleteBeta(double a, double b, double x);

/// Cumulative distribution of Student's t with `dof` degrees of freedom (dof > 0).
double studentTCdf(double t, double dof);

/// Quantile of Student's t: the t with studentTCdf(t, dof) = p, for 0 < p < 1.
double studentTQuantile(double p, double dof);

/// Standard normal cumulative distribution.
double normalCdf(double z);

/// Half-width, in standard errors, of the interval with the same coverage as +-k sigma of a
/// normal distribution when the variance is estimated with `dof` degrees of freedom.
/// (k = 2 and dof = 10 give 2.28.)
double studentTSigmaMultiplier(double k, double dof);

}  // namespace granflow::flowrule
