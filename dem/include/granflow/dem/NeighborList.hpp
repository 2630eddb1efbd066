#pragma once
// Verlet list with a skin, built from a cell list, periodic in the box directions whose
// length is > 0. Each pair carries its tangential-spring history, which survives rebuilds
// (looked up in the previous, sorted list) and periodic wrapping (pairs are identified by
// particle indices, separations by minimum image).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "granflow/dem/Particles.hpp"

namespace granflow::dem {

struct Box {
  double Lx = 0.0, Ly = 0.0, Lz = 0.0;  ///< periodic lengths (d); 0: not periodic
  /// Minimum-image separation component, for |d| < 1.5 L (always true for list pairs and
  /// positions kept inside the box); branches instead of a rounding call in the hot loop.
  static double wrap(double d, double L) {
    if (L <= 0.0) return d;
    if (d > 0.5 * L) return d - L;
    if (d < -0.5 * L) return d + L;
    return d;
  }
};

struct Pair {
  std::uint32_t i, j;          ///< i < j
  double mEff = 0.0;           ///< 1 / (1/m_i + 1/m_j), set when the list is built
  double sqrtMEff = 0.0;       ///< its square root (the restitution damping's factor)
  std::array<double, 3> xi{};  ///< tangential spring (d)
  bool touching = false;       ///< in contact at the last force evaluation
};

class NeighborList {
 public:
  NeighborList(const Box& box, double skin);
  /// Rebuilds if any particle moved more than skin/2 since the last build (or never built).
  /// Returns true when it rebuilt.
  bool update(const Particles& p);
  /// Whether update() would rebuild, from particles [begin, end) alone: the list was never
  /// built for p's count, or one of them moved more than skin/2 (threads check their ranges).
  bool needsBuild(const Particles& p, std::size_t begin, std::size_t end) const;
  void build(const Particles& p);
  std::vector<Pair>& pairs() { return pairs_; }
  const std::vector<Pair>& pairs() const { return pairs_; }
  long rebuilds() const { return rebuilds_; }
  /// The positions at the last build (the displacement reference), for checkpoints.
  const std::vector<double>& referenceX() const { return x0_; }
  const std::vector<double>& referenceY() const { return y0_; }
  const std::vector<double>& referenceZ() const { return z0_; }
  /// Restores a list exactly as it was (pairs with histories, reference positions, count).
  void restore(std::vector<Pair> pairs, std::vector<double> x0, std::vector<double> y0, std::vector<double> z0, long rebuilds);
  double skin() const { return skin_; }
  /// The pairs by sphere, for a force gather over spheres (threads) that sums each sphere's
  /// contributions in pair order, as the serial loop does: sphere s is the i of the pairs
  /// [firstAsI()[s], firstAsI()[s + 1]) (the list is sorted by i) and the j of the pairs
  /// asJ()[firstAsJ()[s] .. firstAsJ()[s + 1]), in increasing pair index. Kept up to date by
  /// build() and restore().
  const std::vector<std::uint32_t>& firstAsI() const { return firstAsI_; }
  const std::vector<std::uint32_t>& firstAsJ() const { return firstAsJ_; }
  const std::vector<std::uint32_t>& asJ() const { return asJ_; }
  /// Changes whenever the pairs do (every build and restore): what a user of the pair indices
  /// compares to know its own tables are stale.
  long generation() const { return generation_; }

 private:
  void indexBySphere(std::size_t spheres);
  Box box_;
  double skin_;
  std::vector<Pair> pairs_;
  std::vector<double> x0_, y0_, z0_;
  std::vector<std::uint32_t> firstAsI_, firstAsJ_, asJ_;
  long rebuilds_ = 0;
  long generation_ = 0;
};

/// All pairs closer than r_i + r_j + skin by brute force (for tests).
std::vector<std::pair<std::uint32_t, std::uint32_t>> bruteForcePairs(const Particles& p, const Box& box, double skin);

}  // namespace granflow::dem
