#pragma once
// Sphere DEM: velocity Verlet for translation and rotation, the contact law of ContactLaw.hpp
// between spheres and against an optional flat frictional wall z = z0, gravity g (|g| = 1 in
// units of g), periodic box directions. Pure computation; checks throw DemError naming the
// particle, the step and the time.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "granflow/dem/Bodies.hpp"
#include "granflow/dem/ContactLaw.hpp"
#include "granflow/dem/NeighborList.hpp"
#include "granflow/dem/Particles.hpp"

namespace granflow::dem {

class DemError : public std::runtime_error {
 public:
  explicit DemError(const std::string& what) : std::runtime_error(what) {}
};

struct FlatWall {
  double z0 = 0.0;  ///< the plane z = z0, normal +z
};

struct DemSettings {
  ContactLaw contact;
  Box box;
  std::array<double, 3> gravity{0.0, 0.0, -1.0};  ///< g (sin theta, 0, -cos theta) on a slope
  double dt = 6.26e-5;                              ///< tau
  double skin = 0.1;                                ///< d
  /// The near lists' skin (NearPairs.hpp: each step screens only the list's pairs that were this
  /// close at their part's last near build); 0 screens every pair of the list. The results are
  /// the same bits either way.
  double nearSkin = 0.01;  ///< d
  std::optional<FlatWall> wall;
  double maxOverlap = 0.05;  ///< of the smaller diameter: beyond it the run stops
  /// The step runs on OpenMP threads only above this many pairs (one parallel region per step,
  /// three barriers): on the 2-vCPU machine measured here two threads gave 0.94x one at H = 4 d
  /// (475 spheres, about 3000 pairs) and 1.6x at H = 20 d (2230 spheres, about 15 000 pairs).
  long parallelPairThreshold = 10000;
  /// A moving particle below this z has fallen through the base: the run stops.
  double lossBelowZ = -1e300;
  /// Renumber the moving spheres in cell order at every neighbour-list build (the build's own
  /// cells, NeighborList::buildCellOrder, whose search then halves; rods by their centres,
  /// SpatialOrder.hpp), so that each thread's contiguous range of spheres stays a layer of the flow (after a long
  /// shear the rained order is mixed: 39 % of the pairs crossed between two threads' ranges in
  /// steady flow at 25 deg). The order depends on positions alone, so results stay independent of
  /// the thread count. Off by default, so that sphere k of a test stays sphere k; the chute
  /// presets turn it on. The leading fixed spheres (the base) keep their places; clumps are
  /// renumbered by body (their centres in cell order), each body's spheres kept together.
  bool renumberSpheres = false;
};

/// The engine's complete state as plain data (docs/physics.md §6: a checkpoint is this, so a
/// resumed run takes the same code path as a continued one and is bit-identical to it).
struct EngineState {
  Particles particles;  ///< including the forces and torques of the last evaluation
  std::vector<Pair> pairs;
  std::vector<double> listX0, listY0, listZ0;  ///< Verlet displacement reference
  long listRebuilds = 0;
  std::array<double, 4> listFrame{};  ///< the list test's frame velocity (NeighborList::frame)
  long listBuiltStep = 0;             ///< the step at which the list was built
  std::vector<std::array<double, 3>> wallXi;
  std::optional<Bodies> bodies;  ///< clump scenes only
  /// Sphere k is sphere origin[k] of the particles the run began with, body k body bodyOrigin[k]
  /// of its bodies (empty: the identity).
  std::vector<std::uint32_t> origin, bodyOrigin;
  double time = 0.0, maxOverlapSeen = 0.0;
  long steps = 0, collisions = 0;
};

class PartGate;
class PartBalance;
class NearPairs;
class SpinBarrier;

class DemEngine {
 public:
  /// Throws DemError if dt > t_c/20 of the lightest pair (with the largest safe dt).
  DemEngine(Particles particles, const DemSettings& settings);

  /// Clumps: `particles` holds the fixed base followed by the bodies' sub-spheres (Bodies::add).
  DemEngine(Particles particles, Bodies bodies, const DemSettings& settings);
  /// Continues from a saved state exactly (no force re-evaluation: the springs are not touched).
  DemEngine(const EngineState& state, const DemSettings& settings);
  EngineState state() const;
  DemEngine(DemEngine&&) noexcept;
  DemEngine& operator=(DemEngine&&) noexcept;
  ~DemEngine();

  void step();
  /// `steps` steps (on a team of threads: in one parallel region).
  void run(long steps);

  /// The particles. For clumps the spheres' velocities at the end of a step are placed from
  /// their bodies only here, when someone looks (the next step places the spheres anew
  /// before it needs them): the same values, without a second placement per step.
  const Particles& particles() const {
    syncSpheres();
    return p_;
  }
  /// Sphere k of particles() is sphere origin()[k] of the particles the engine began with (the
  /// identity unless DemSettings::renumberSpheres). Indices into particles() (lockRotation, a
  /// test's sphere k) hold until the next list build.
  const std::vector<std::uint32_t>& origin() const { return origin_; }
  /// particles() and bodies() in the order the engine began with: for outputs that follow
  /// spheres by index, and for a new engine's start (its body ids too are those it began with).
  std::pair<Particles, std::optional<Bodies>> inOriginalOrder() const;
  Particles particlesInOriginalOrder() const { return inOriginalOrder().first; }
  /// Body k of bodies() is body bodyOrigin()[k] of those the engine began with (empty for spheres).
  const std::vector<std::uint32_t>& bodyOrigin() const { return bodyOrigin_; }
  /// The clumps (nullptr for a scene of spheres).
  const Bodies* bodies() const { return bodies_ ? &*bodies_ : nullptr; }
  Particles& particles() {
    syncSpheres();
    return p_;
  }
  double time() const { return time_; }
  long steps() const { return steps_; }
  const NeighborList& neighbors() const { return list_; }
  /// Translational + rotational kinetic energy of the moving particles (m g d).
  double kineticEnergy() const;
  /// Elastic energy stored in the normal and tangential springs (m g d).
  double elasticEnergy() const;
  /// Sphere-sphere contacts that began since the start.
  long collisions() const { return collisions_; }
  /// Largest overlap seen in the last force evaluation, relative to the smaller diameter.
  double maxOverlapSeen() const { return maxOverlapSeen_; }
  /// The contact time of the lightest pair (base and wall contacts included), tau.
  double lightestContactTime() const { return tcMin_; }
  /// dt exceeds t_c / 35 (allowed, but coarse).
  bool coarseStep() const { return settings_.dt > tcMin_ / 35.0; }
  /// Tilts gravity (e.g. the 60 deg acceleration phase, then the slope angle). The stored forces
  /// change by m (g_new - g_old) only: contacts are not re-evaluated (that would advance the
  /// tangential springs a second time at the same positions).
  void setGravity(const std::array<double, 3>& g);
  /// Pairs above which the force loop runs on OpenMP threads (DemSettings).
  void setParallelPairThreshold(long pairs) { settings_.parallelPairThreshold = pairs; }
  /// Keep the contact forces of every pair from the next step on (for stress observables; off
  /// by default, it costs a store per pair).
  void setRecordContactForces(bool on) {
    recordContacts_ = on;
    if (!on) pairForce_.clear();
  }
  /// Contact forces are recorded and available for the current positions.
  bool contactForcesReady() const { return recordContacts_ && pairForce_.size() == kContactSlot * list_.pairs().size(); }
  bool recordsContactForces() const { return recordContacts_; }
  /// kContactSlot values per neighbour pair: the force on j, then n x F_t with n the unit
  /// normal from i to j and F_t the tangential force on j (the torques on i and j are -r_i and
  /// -r_j times it); valid where the pair is touching.
  static constexpr std::size_t kContactSlot = 6;
  const std::vector<double>& contactForces() const { return pairForce_; }
  const Box& box() const { return settings_.box; }
  /// Builds of the parts' near lists so far (DemSettings::nearSkin; not part of the state).
  long nearListBuilds() const;
  const DemSettings& settings() const { return settings_; }
  /// Locks rotation of particle i (tests, and users who want frictional sliders).
  void lockRotation(std::size_t i) { p_.invInertia[i] = 0.0; }

 private:
  void computeForces();
  /// The list rebuilt when a sphere moved beyond half the skin, after the renumbering.
  void updateList();
  /// The list's test over part t (of `parts`), spheres [b, e), at step `step`, with the part's
  /// near test in the same pass.
  bool partMoved(int t, int parts, std::size_t b, std::size_t e, long step);
  /// The same rebuild by a team of threads (every thread of the region calls it; the
  /// renumbering is one thread's, the build the team's).
  void rebuildListInTeam(int me, int team);
  /// The spheres in cell order (DemSettings::renumberSpheres), with everything indexed by them.
  void renumber();
  // The force loop's jobs (DemEngine.cpp): the owner-computes partition of the spheres, the
  // crossing pairs (a thread's share of them), a part's own spheres, and the per-pair slots with their gather (kept
  // when contact forces are recorded).
  int forceParts() const;
  bool partitionStale(int parts) const;
  void partitionSpheres(int parts);
  void wallForces(std::size_t begin, std::size_t end, double& overlap);
  void kickDrift(std::size_t begin, std::size_t end);
  bool kickCheck(std::size_t begin, std::size_t end);
  void crossingForces(std::size_t begin, std::size_t end, double& overlap, long& started);
  void crossingShare(int thread, int team, std::uint32_t round, double& overlap, long& started);
  void waitForEarlierParts(int thread, int team, std::uint32_t round, int spins, SpinBarrier& barrier) const;
  void stepSpheres();
  long stepInTeam(long steps);
  void ownedForces(int part, long step, double& overlap, long& started);
  void slotForces(bool parallel, double& overlap, long& started);
  void check() const;
  void checkTimeStep();
  void stepBodies();
  void driftBodies(std::size_t b0, std::size_t b1);
  bool kickBodies(std::size_t b0, std::size_t b1);
  void gatherToBodies(std::size_t b0, std::size_t b1);
  void syncSpheres() const;
  // Mutable for syncSpheres alone: placing the spheres from their bodies changes no state
  // that the dynamics reads before the next placement.
  mutable Particles p_;
  mutable bool spheresBehind_ = false;  // clumps: the spheres' velocities are a half step old
  DemSettings settings_;
  NeighborList list_;
  std::vector<std::array<double, 3>> wallXi_;
  std::optional<Bodies> bodies_;
  bool rods_ = false;  // bodies_->areRods(): exact symmetric rotation, spheres placed on the axis
  std::uint32_t rodCount_ = 0;  // bodies_->uniformCount(0, size): spheres per rod when all rods are alike, else 0
  std::vector<std::uint32_t> origin_, bodyOrigin_;
  std::size_t fixedLead_ = 0;  // the leading fixed spheres (the base), never renumbered
  std::vector<double> pairForce_;  // kContactSlot per pair: force on j, then n x F_t
  std::vector<char> touching_;     // per pair, beside the slots: in contact at this evaluation
  // The owner-computes partition: part t owns spheres [owned_[t], owned_[t + 1]); crossing_
  // lists the pairs whose j lies in a later part than i, part by part (part t's from
  // crossingFirst_[t]), each evaluated by the thread of its i's part. Valid for the list
  // generation it was made for.
  std::vector<std::uint32_t> owned_;
  std::vector<std::uint32_t> crossing_, crossingFirst_;
  std::unique_ptr<PartGate> gate_;  // a part's crossing slots written (TeamSync.hpp)
  std::unique_ptr<PartBalance> balance_;  // the parts' shares of the cost, from their measured times
  std::unique_ptr<NearPairs> near_;       // the pairs each part screens (valid for the partition)
  long partitionGeneration_ = -1;
  double time_ = 0.0, tcMin_ = 0.0, maxOverlapSeen_ = 0.0;
  long steps_ = 0, collisions_ = 0;
  long listBuiltStep_ = 0;  ///< steps_ when the list was last built
  /// Time from the list's build to the step numbered `step` (steps_ of them done before it).
  double sinceListBuild(long step) const;
  bool recordContacts_ = false;
};

}  // namespace granflow::dem
