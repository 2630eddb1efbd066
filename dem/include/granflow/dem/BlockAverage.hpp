#pragma once
// Standard error of the mean of a correlated time series by block averaging (Flyvbjerg &
// Petersen 1989, J. Chem. Phys. 91, 461): neighbouring samples are averaged pairwise level
// after level; once blocks are longer than the correlation time their means are independent
// and sigma_k = sqrt(var_k / (n_k - 1)) stops growing. The estimate is the largest sigma_k
// over the levels that still have at least minBlocks blocks (the plateau, or the most
// conservative value when the series is too short to reach one, flagged as not converged).
// A series shorter than minBlocks gets the naive error, flagged as not converged.
#include <cstddef>
#include <vector>

namespace granflow::dem {

struct BlockEstimate {
  double mean = 0.0;
  double stdError = 0.0;     ///< of the mean
  double naiveError = 0.0;   ///< sigma / sqrt(n), as if the samples were independent
  int level = 0;             ///< blocks of 2^level samples gave stdError
  bool converged = false;    ///< the estimate reached a plateau (two levels agree within their error)
  std::size_t samples = 0;
};

BlockEstimate blockAverage(const std::vector<double>& series, std::size_t minBlocks = 16);

}  // namespace granflow::dem
