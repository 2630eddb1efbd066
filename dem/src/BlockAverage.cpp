#include "granflow/dem/BlockAverage.hpp"

#include <algorithm>
#include <cmath>

namespace granflow::dem {

BlockEstimate blockAverage(const std::vector<double>& series, std::size_t minBlocks) {
  BlockEstimate r;
  r.samples = series.size();
  if (series.empty()) return r;
  std::vector<double> x = series;
  double sum = 0.0;
  for (double v : x) sum += v;
  r.mean = sum / static_cast<double>(x.size());
  std::vector<double> sigma, sigmaErr;
  while (x.size() >= std::max<std::size_t>(minBlocks, 2)) {
    const double n = static_cast<double>(x.size());
    double var = 0.0;
    for (double v : x) var += (v - r.mean) * (v - r.mean);
    var /= n;
    const double s = std::sqrt(var / (n - 1.0));
    sigma.push_back(s);
    sigmaErr.push_back(s / std::sqrt(2.0 * (n - 1.0)));  // the error of sigma itself
    std::vector<double> next(x.size() / 2);
    for (std::size_t k = 0; k < next.size(); ++k) next[k] = 0.5 * (x[2 * k] + x[2 * k + 1]);
    x = std::move(next);
  }
  if (sigma.empty()) {
    // Too short for blocking: the naive error, flagged as not converged.
    const double n = static_cast<double>(series.size());
    if (series.size() >= 2) {
      double var = 0.0;
      for (double v : series) var += (v - r.mean) * (v - r.mean);
      r.naiveError = r.stdError = std::sqrt(var / (n * (n - 1.0)));
    }
    return r;
  }
  r.naiveError = sigma.front();
  const auto best = std::max_element(sigma.begin(), sigma.end());
  r.stdError = *best;
  r.level = static_cast<int>(best - sigma.begin());
  // Plateau: some level agrees with the one above it within the upper level's error.
  for (std::size_t k = 0; k + 1 < sigma.size(); ++k)
    if (sigma[k + 1] - sigma[k] < sigmaErr[k + 1] && sigma[k] > 0.5 * r.stdError) r.converged = true;
  return r;
}

}  // namespace granflow::dem
