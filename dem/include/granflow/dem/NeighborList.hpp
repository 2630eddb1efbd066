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
  /// wrap() as two selects, for vector loops (compiled without trap semantics, or the compiler
  /// will not if-convert them); the same value for every d and every L >= 0 (L = 0 leaves d).
  [[gnu::always_inline]] static double wrapSelect(double d, double L) {
    const double h = 0.5 * L;
    d = d > h ? d - L : d;
    return d < -h ? d + L : d;
  }
  /// A position into [0, L) by one shift (a particle moves far less than L in a step), as
  /// selects; L = 0 (not periodic) leaves v as it is.
  [[gnu::always_inline]] static double intoBox(double v, double L) {
    v = v >= L ? v - L : v;
    return v < 0.0 ? v + L : v;
  }
  /// wrap() by rounding, d - L rint(d / L), given invL = 1/L (0 for an open direction): three
  /// operations instead of wrapSelect's six, for the contact screen (compiled without errno and
  /// trap semantics, rint is one instruction). For |d| < 1.5 L this is wrap()'s value (d - L
  /// exactly rounded, or d) except at exactly half the box, far out of any pair's reach.
  [[gnu::always_inline]] static double wrapRound(double d, double L, double invL) { return d - L * std::nearbyint(d * invL); }
};

struct ListDisplacementTest;  // ListDisplacement.hpp (the engine's own)

struct Pair {
  std::uint32_t i, j;          ///< i < j
  double mEff = 0.0;           ///< 1 / (1/m_i + 1/m_j), set when the list is built
  double sqrtMEff = 0.0;       ///< its square root (the restitution damping's factor)
  std::array<double, 3> xi{};  ///< tangential spring (d); zero whenever touching is false
  bool touching = false;       ///< in contact at the last force evaluation
};

class NeighborList {
 public:
  NeighborList(const Box& box, double skin);
  /// Whether the list needs a build, from particles [begin, end) alone (threads check their
  /// ranges), `elapsed` tau after the last build: it was never built for p's count, or a pair may
  /// have come within reach that the list does not hold. Two moving spheres come a skin closer
  /// only if their displacements differ by a skin, so the test measures each moving sphere's
  /// displacement from a frame that moves with the flow (frame() times elapsed: a velocity
  /// along x linear in the sphere's height at the build, constant across), against its share of
  /// the skin (skin/2 less what the frame's shear may move two neighbours apart,
  /// ListDisplacement.cpp); a moving sphere inside the band where it could touch a fixed sphere
  /// (the base does not move) is held to a plain displacement of one skin. A chute flow, sheared
  /// from u_b at the base to u_s at the surface, then keeps its list for several times the
  /// skin / (2 u_s) of the plain skin/2 test. The engine then renumbers the spheres
  /// (SpatialOrder.hpp) and builds.
  bool needsBuild(const Particles& p, std::size_t begin, std::size_t end, double elapsed) const;
  /// The same test for another reference: whether a moving sphere of [begin, end) may have come
  /// `skin` closer to a neighbour (a pair of the list) than it was at (x0, y0, z0)[i], `elapsed` tau
  /// ago, measured from this list's frame (a frame of constant velocity serves any reference time).
  bool mayHaveClosed(const Particles& p, const double* x0, const double* y0, const double* z0, std::size_t begin,
                     std::size_t end, double elapsed, double skin) const;
  /// Another reference for the test: positions, the time since them and a skin.
  struct Reference {
    const double *x0, *y0, *z0;
    double elapsed, skin;
  };
  /// needsBuild and mayHaveClosed(other) in one pass over [begin, end) (the engine's near lists
  /// test at every step too): returns needsBuild's verdict and sets `closed` to the other's.
  bool needsBuild(const Particles& p, std::size_t begin, std::size_t end, double elapsed, const Reference& other,
                  bool& closed) const;
  /// The velocity of the frame the test above moves with, (vx0 + shear z, vy, vz) at height z, as
  /// {vx0, shear, vy, vz}: at the last build, vx fitted by least squares to the moving spheres'
  /// heights, vy and vz the midranges of theirs (any frame keeps the test exact; these keep the
  /// spheres' displacements from it small).
  const std::array<double, 4>& frame() const { return frame_; }
  void build(const Particles& p) { buildInTeam(p, 0, 1); }
  /// The build shared by a team of threads: every thread of the team (an OpenMP parallel region
  /// of `team` threads) calls it with its index; it holds barriers, so all of them must. Each
  /// thread searches the neighbours of one range of spheres, and the ranges are joined in order:
  /// the list is the one-thread build's, bit for bit, for any team.
  void buildInTeam(const Particles& p, int me, int team);
  std::vector<Pair>& pairs() { return pairs_; }
  const std::vector<Pair>& pairs() const { return pairs_; }
  long rebuilds() const { return rebuilds_; }
  /// The positions at the last build (the displacement reference), for checkpoints.
  const std::vector<double>& referenceX() const { return x0_; }
  const std::vector<double>& referenceY() const { return y0_; }
  const std::vector<double>& referenceZ() const { return z0_; }
  /// Restores a list exactly as it was (pairs with histories, reference positions, count,
  /// frame) for the particles p.
  void restore(const Particles& p, std::vector<Pair> pairs, std::vector<double> x0, std::vector<double> y0, std::vector<double> z0,
               long rebuilds, const std::array<double, 4>& frame);
  double skin() const { return skin_; }
  /// The order of spheres [first, n) by the cells of the grid a build over p would use (z
  /// slowest, ties in their current order; [0, first) keep their places; order[k] is the current
  /// index of the sphere that goes to k). A build right after renumbering by it searches only the
  /// later half of each moving sphere's neighbour cells, since the earlier half holds only
  /// smaller indices (the list is the same either way).
  std::vector<std::uint32_t> buildCellOrder(const Particles& p, std::size_t first) const;
  /// The spheres were renumbered (sphere k is the one that was order[k], SpatialOrder.hpp): the
  /// pairs, their histories and the displacement reference follow them. A pair whose ends swap
  /// order keeps i < j with its spring negated (the spring is j's displacement relative to i's).
  void renumber(const std::vector<std::uint32_t>& order);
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
  /// The displacement test (ListDisplacement.hpp) from reference (x0, y0, z0), `elapsed` tau ago.
  ListDisplacementTest displacementTest(const Particles& p, const double* x0, const double* y0, const double* z0, double elapsed,
                                        double skin) const;
  /// A sphere as the neighbour search reads it, copied in cell order (each neighbour cell is one
  /// contiguous run of memory).
  struct Candidate {
    double x, y, z, r;
    std::uint32_t index;
    std::int32_t body;  ///< -1: pairs with everything; else not with its own body
    bool fixed;
  };
  /// The cell list of one build.
  struct CellGrid {
    int nc[3] = {1, 1, 1};
    double origin[3] = {0.0, 0.0, 0.0}, size[3] = {1.0, 1.0, 1.0}, L[3] = {0.0, 0.0, 0.0};
    std::vector<int> cells;                  ///< 3 per sphere
    std::vector<std::uint32_t> cellId, start;
    std::vector<Candidate> sorted;
    bool inCellOrder = false;  ///< the fixed spheres first, then the moving ones by cellId
    /// The cell of a point: its three indices into c, its id returned (z slowest).
    std::uint32_t place(double x, double y, double z, int* c) const;
  };
  /// The grid a build lays over p (its cells at least a pair's reach wide).
  void layOutGrid(const Particles& p, CellGrid& g) const;
  /// The grid, and the spheres' ranges of the `team` searches (of about equal pairs by the last list).
  void sortIntoCells(const Particles& p, int team);
  /// Pairs (i, j > i) of spheres i in [i0, i1), sorted, with the tangential history of the last list.
  void searchRange(const Particles& p, std::size_t i0, std::size_t i1, std::vector<Pair>& out) const;
  /// Joins the ranges' pairs into the list, resets the displacement reference and the index.
  void finishBuild(const Particles& p, int team);
  void indexBySphere(std::size_t spheres);
  /// The largest moving radius, and the z band within which a moving sphere can touch a fixed
  /// one (fixed spheres do not move).
  void findReach(const Particles& p);
  Box box_;
  double skin_;
  CellGrid grid_;
  std::vector<std::vector<Pair>> ranges_;  ///< each search's pairs (kept: their capacity is reused)
  std::vector<std::size_t> split_;         ///< search t covers spheres [split_[t], split_[t + 1])
  std::vector<Pair> pairs_;
  std::vector<double> x0_, y0_, z0_;
  std::array<double, 4> frame_{};
  double rMaxMoving_ = 0.0;
  double bandLo_ = 1e300, bandHi_ = -1e300;  ///< empty without fixed spheres
  std::vector<std::uint32_t> firstAsI_, firstAsJ_, asJ_;
  long rebuilds_ = 0;
  long generation_ = 0;
};

/// All pairs closer than r_i + r_j + skin by brute force (for tests).
std::vector<std::pair<std::uint32_t, std::uint32_t>> bruteForcePairs(const Particles& p, const Box& box, double skin);

}  // namespace granflow::dem
