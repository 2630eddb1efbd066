#pragma once
// A second, thinner Verlet list inside the neighbour list, one per part of the force loop: the
// pairs a part's screen visits. In chute flow only 11-14 % of the list's pairs touch at a step
// (32 % in a bed at rest) and every pair is screened at every step; the pairs whose gap was
// at least the near skin at the part's last near build cannot touch before its next one, which
// comes when one of the part's spheres may have closed that gap (NeighborList::mayHaveClosed, the
// list's own test with this skin and these reference positions). A pair out of contact that the
// screen visits changes nothing, so the forces, the springs and every other result are those of
// a screen of every pair, bit for bit, whatever the near lists hold: they are not part of the
// engine's state (a checkpoint or a change of partition starts them again).
#include "granflow/dem/NeighborList.hpp"
#include "granflow/dem/Particles.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace granflow::dem {

class NearPairs {
 public:
  /// Every part's near list is stale (a new list, a new partition of `parts` parts, or a restore).
  void reset(int parts, std::size_t spheres);
  /// Part `part` (spheres [b, e), pairs [firstAsI[b], firstAsI[e]) of the list) at step `step`:
  /// rebuilt first if stale or if a sphere of the part may have closed a gap of `skin` since
  /// its last build (dt: the step's length); returns its pairs, in increasing order: every pair
  /// whose j lies past the part (evaluated before by the crossing pass, and read back in pair
  /// order), and the part's own pairs whose gap was below the skin at the build.
  const std::vector<std::uint32_t>& pairsOf(int part, const NeighborList& list, const Particles& p, const Box& box,
                                            std::size_t b, std::size_t e, long step, double dt, double skin);
  /// The list's test over part `part`'s spheres [b, e) at step `step`, after their drift
  /// (NeighborList::needsBuild, `sinceList` tau after the list's build), with the part's own near
  /// test in the same pass: returns the list's verdict and keeps the near one for this step's
  /// pairsOf, which then need not test again.
  bool listNeedsBuild(int part, const NeighborList& list, const Particles& p, std::size_t b, std::size_t e, long step, double dt,
                      double skin, double sinceList);
  long builds() const;

 private:
  void build(int part, const NeighborList& list, const Particles& p, const Box& box, std::size_t b, std::size_t e, long step,
             double skin);
  struct Part {
    std::vector<std::uint32_t> pairs;
    long builtStep = 0;
    long testedStep = -1;  ///< the step whose near test listNeedsBuild made; its verdict:
    bool closed = false;
    long builds = 0;
    bool valid = false;
  };
  std::vector<Part> parts_;
  std::vector<double> x0_, y0_, z0_;  ///< each sphere's position at its part's last near build
};

}  // namespace granflow::dem
