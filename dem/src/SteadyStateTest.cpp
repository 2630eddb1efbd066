#include "granflow/dem/SteadyStateTest.hpp"

#include <cmath>

namespace granflow::dem {

TrendEstimate trailingTrend(const std::vector<double>& t, const std::vector<double>& y, double window) {
  TrendEstimate e;
  if (t.empty() || t.size() != y.size()) return e;
  const double t0 = t.back() - window;
  std::size_t first = t.size();
  while (first > 0 && t[first - 1] >= t0) --first;
  const std::size_t n = t.size() - first;
  e.samples = static_cast<int>(n);
  if (n < 3) return e;
  double st = 0.0, sy = 0.0;
  for (std::size_t k = first; k < t.size(); ++k) { st += t[k]; sy += y[k]; }
  const double tm = st / static_cast<double>(n), ym = sy / static_cast<double>(n);
  double stt = 0.0, sty = 0.0;
  for (std::size_t k = first; k < t.size(); ++k) {
    stt += (t[k] - tm) * (t[k] - tm);
    sty += (t[k] - tm) * (y[k] - ym);
  }
  const double b = stt > 0.0 ? sty / stt : 0.0;
  double ss = 0.0;
  for (std::size_t k = first; k < t.size(); ++k) {
    const double r = y[k] - ym - b * (t[k] - tm);
    ss += r * r;
  }
  const double span = t.back() - t[first];
  e.mean = ym;
  e.change = b * span;
  e.changeErr = stt > 0.0 ? std::sqrt(ss / static_cast<double>(n - 2) / stt) * span : 0.0;
  return e;
}

bool isSteady(const TrendEstimate& e, double tolerance) {
  if (e.samples < 3) return false;
  const double scale = std::fabs(e.mean);
  const double change = std::fabs(e.change);
  if (change > tolerance * scale) return false;
  return change <= 2.0 * e.changeErr || change <= 0.25 * tolerance * scale;
}

}  // namespace granflow::dem
