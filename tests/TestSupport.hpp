#pragma once
// Helpers shared by the Catch2 tests: seeded noise and coverage counting.
#include <cmath>
#include <random>

#include "granflow/flowrule/Statistics.hpp"

namespace granflow::test {

/// Is |estimate - truth| within the Student-t interval equivalent to +-2 sigma?
inline bool withinTwoSigma(double estimate, double stdError, double truth, double dof) {
  return std::fabs(estimate - truth) <= flowrule::studentTSigmaMultiplier(2.0, dof) * stdError;
}

}  // namespace granflow::test
