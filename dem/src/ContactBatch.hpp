#pragma once
// The pair contact of the paper's model (ContactLaw.hpp: linear spring-dashpot normal force, not
// clamped, as LAMMPS; Cundall-Strack tangential spring capped by Coulomb) for a batch of
// neighbour pairs at a time, in two passes:
//   1. a screen of every pair's separation without data-dependent branches (two thirds of the
//      Verlet list is not in contact in dense flow, and a branch on it is mispredicted often),
//      which leaves one bit per pair; the pairs in contact, and the few whose contact began or
//      ended, are then visited by their bits;
//   2. the pairs in contact, kContactLanes at a time in vector lanes (ContactLanes), each lane
//      computing exactly what one pair alone would.
// Every force path of the engine (a part's own pairs, the crossing pairs, the recorded slots)
// goes through this one kernel, so a pair's force has the same bits whichever path, thread or
// lane computes it: results stay bit-identical across thread counts.
#include "LinearSpringDashpot.hpp"
#include "granflow/dem/NeighborList.hpp"
#include "granflow/dem/Particles.hpp"

#include <cstddef>
#include <cstdint>

namespace granflow::dem {

/// Pairs in contact per block of the vectorised contact law (4 doubles: one AVX2 register).
constexpr int kContactLanes = 4;
/// Pairs screened per batch.
constexpr int kBatchPairs = 64;
static_assert(kBatchPairs <= 64, "the screen keeps one bit per pair of a batch in a 64-bit word");
/// Values per pair's force: the force on j, then n x F_t (the torques are -r_i and -r_j times it).
constexpr int kForceValues = 6;

/// The contact law's constants as the lanes read them.
struct ContactConstants {
  double kn;
  TangentialConstants tangential;
  // c_n = bySqrtMEff sqrt(m_eff) + byMEff m_eff, one factor zero: 2 zeta sqrt(k_n) and 0 in the
  // restitution form, 0 and gamma_n in the FixedGamma one (no branch on the form in the lanes,
  // where a bool read keeps GCC from vectorising).
  double bySqrtMEff, byMEff;
  ContactConstants(const ContactLaw& law, double dt);
};

/// The pairs in contact of one batch, a structure of arrays: pair e of the batch in element e
/// of every array; the contact law runs over them kContactLanes at a time (one pair per lane).
struct ContactLanes {
  static constexpr int N = kBatchPairs;
  // In: separation j - i (wrapped) and its square, radii, velocities and angular velocities of
  // both spheres, the pair's effective mass and its spring. (alignas on each array, not on a
  // typedef of one: GCC then cannot form vectors of the elements.)
  alignas(32) double dx[N], dy[N], dz[N], dist2[N], ri[N], rj[N];
  alignas(32) double vix[N], viy[N], viz[N], vjx[N], vjy[N], vjz[N];
  alignas(32) double wix[N], wiy[N], wiz[N], wjx[N], wjy[N], wjz[N];
  alignas(32) double mEff[N], sqrtMEff[N];
  // In and out: the tangential spring.
  alignas(32) double xi0[N], xi1[N], xi2[N];
  // Out: the force on j, n x F_t, and the overlap over the smaller diameter.
  alignas(32) double f[kForceValues][N];
  alignas(32) double ratio[N];
};

/// The contact law for pairs [0, kContactLanes * blocks) of b (ContactBatch.cpp, compiled to
/// vector code).
void evaluateContactLanes(ContactLanes& b, int blocks, const ContactConstants& c);

/// A pair in contact, in pair order, and where its force is: value v at force[v * stride] (a
/// slot's values are contiguous, the lanes' a structure of arrays).
struct PairHit {
  std::uint32_t pair;
  std::uint32_t stride;
  const double* force;  ///< kForceValues values
};

/// The pairs of a batch: pairs[idx[m]], or pairs[first + m] when idx is null (a part's own run
/// of the list, which then reads no index).
struct PairSpan {
  const std::uint32_t* idx;
  std::uint32_t first;
};

class ContactBatch {
 public:
  ContactBatch(const Particles& p, const Box& box, const ContactLaw& law, double dt);

  /// Screens and evaluates the n pairs of `span` (n <= kBatchPairs, in pair order). A pair with
  /// j >= jLimit is not evaluated (a crossing pair, evaluated before): if it touched, its force
  /// is read from its slot `slots + kForceValues * k`. Any other pair out of contact has its spring
  /// released; in contact, it gets its new spring and its force, written to its slot when
  /// `toSlots`, else left in this batch's lanes (read through the hits before the next run). Fills hits[0 ..) with the pairs in contact in order
  /// and returns their count; raises overlap (delta over the smaller diameter) and counts the
  /// contacts that started.
  int run(Pair* pairs, PairSpan span, int n, std::uint32_t jLimit, double* slots, bool toSlots,
          PairHit* hits, double& overlap, long& started);

 private:
  /// Bit m for pair idx[m] of a batch.
  struct ScreenBits {
    std::uint64_t touches;   ///< in contact now (crossing pairs excepted)
    std::uint64_t was;       ///< in contact at the last evaluation
    std::uint64_t crossing;  ///< j >= jLimit: evaluated before
  };
  /// The separations of the span's pairs into sdx_ .. sd2_, and the batch's bits.
  ScreenBits screenBatch(const Pair* pairs, PairSpan span, int n, std::uint32_t jLimit);
  template <bool WrapZ, bool MayCross, bool Listed>
  ScreenBits screen(const Pair* pairs, PairSpan span, int n, std::uint32_t jLimit);
  const Particles& P_;
  double Lx_, Ly_, Lz_, invLx_, invLy_, invLz_;  ///< periodic lengths and their inverses (0: open)
  alignas(32) double sdx_[kBatchPairs], sdy_[kBatchPairs], sdz_[kBatchPairs], sd2_[kBatchPairs];
  ContactConstants c_;
  ContactLanes lanes_;
  std::uint32_t evaluated_[kBatchPairs];  // the pairs in contact of this batch, in order
};

}  // namespace granflow::dem
