#include "granflow/dem/DemEngine.hpp"

#include "BodyKicks.hpp"
#include "ContactBatch.hpp"
#include "NearPairs.hpp"
#include "TeamSync.hpp"
#include "granflow/dem/PartBalance.hpp"
#include "SphereKicks.hpp"
#include "LinearSpringDashpot.hpp"
#include "granflow/dem/SpatialOrder.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <atomic>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

namespace granflow::dem {
namespace {
// No j limit: every pair of the batch is evaluated.
constexpr std::uint32_t kNoLimit = 0xffffffffu;
static_assert(kForceValues == static_cast<int>(DemEngine::kContactSlot), "a pair's slot holds the batch kernel's force values");

int maxThreads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}
int cores() {
#ifdef _OPENMP
  return omp_get_num_procs();
#else
  return 1;
#endif
}

int teamSize() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}
int threadIndex() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

struct Vec {
  double x, y, z;
};
inline Vec operator+(Vec a, Vec b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec operator-(Vec a, Vec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec operator*(double s, Vec a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(Vec a, Vec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec cross(Vec a, Vec b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

}  // namespace

namespace {
std::size_t leadingFixed(const Particles& p) {
  std::size_t k = 0;
  while (k < p.size() && p.fixed(k)) ++k;
  return k;
}
}  // namespace

DemEngine::DemEngine(Particles particles, const DemSettings& settings)
    : p_(std::move(particles)), settings_(settings), list_(settings.box, settings.skin), origin_(identityPermutation(p_.size())),
      fixedLead_(leadingFixed(p_)) {
  wallXi_.assign(p_.size(), {0.0, 0.0, 0.0});
  checkTimeStep();
  renumber();
  list_.build(p_);
  computeForces();
}

DemEngine::DemEngine(Particles particles, Bodies bodies, const DemSettings& settings)
    : p_(std::move(particles)), settings_(settings), list_(settings.box, settings.skin), bodies_(std::move(bodies)),
      origin_(identityPermutation(p_.size())), bodyOrigin_(identityPermutation(bodies_->size())), fixedLead_(leadingFixed(p_)) {
  wallXi_.assign(p_.size(), {0.0, 0.0, 0.0});
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (!p_.fixed(i) && (p_.body.size() != p_.size() || p_.body[i] < 0))
      throw DemError("clump engine: moving particle " + std::to_string(i) + " belongs to no body (free spheres and clumps do not mix yet)");
  checkTimeStep();
  rods_ = bodies_->areRods();
  rodCount_ = bodies_->uniformCount(0, bodies_->size());
  bodies_->placeSpheres(0, bodies_->size(), p_, settings_.box.Lx, settings_.box.Ly);
  renumber();
  list_.build(p_);
  computeForces();
  gatherToBodies(0, bodies_->size());
}

DemEngine::DemEngine(DemEngine&&) noexcept = default;
DemEngine& DemEngine::operator=(DemEngine&&) noexcept = default;
DemEngine::~DemEngine() = default;

DemEngine::DemEngine(const EngineState& st, const DemSettings& settings)
    : p_(st.particles), settings_(settings), list_(settings.box, settings.skin), wallXi_(st.wallXi), bodies_(st.bodies),
      origin_(st.origin.empty() ? identityPermutation(p_.size()) : st.origin),
      bodyOrigin_(!bodies_ ? std::vector<std::uint32_t>() : st.bodyOrigin.empty() ? identityPermutation(bodies_->size()) : st.bodyOrigin),
      fixedLead_(leadingFixed(p_)) {
  if (origin_.size() != p_.size() || (bodies_ && bodyOrigin_.size() != bodies_->size()))
    throw DemError("engine state: the sphere or body numbering has the wrong length");
  checkTimeStep();
  rods_ = bodies_ && bodies_->areRods();
  rodCount_ = bodies_ ? bodies_->uniformCount(0, bodies_->size()) : 0;
  list_.restore(p_, st.pairs, st.listX0, st.listY0, st.listZ0, st.listRebuilds, st.listFrame);
  listBuiltStep_ = st.listBuiltStep;
  time_ = st.time;
  maxOverlapSeen_ = st.maxOverlapSeen;
  steps_ = st.steps;
  collisions_ = st.collisions;
}

void DemEngine::syncSpheres() const {
  if (!spheresBehind_) return;
  bodies_->placeSpheres(0, bodies_->size(), p_, settings_.box.Lx, settings_.box.Ly);
  spheresBehind_ = false;
}

EngineState DemEngine::state() const {
  syncSpheres();
  EngineState st;
  st.particles = p_;
  st.pairs = list_.pairs();
  st.listX0 = list_.referenceX();
  st.listY0 = list_.referenceY();
  st.listZ0 = list_.referenceZ();
  st.listRebuilds = list_.rebuilds();
  st.listFrame = list_.frame();
  st.listBuiltStep = listBuiltStep_;
  st.wallXi = wallXi_;
  st.bodies = bodies_;
  st.origin = origin_;
  st.bodyOrigin = bodyOrigin_;
  st.time = time_;
  st.maxOverlapSeen = maxOverlapSeen_;
  st.steps = steps_;
  st.collisions = collisions_;
  return st;
}

std::pair<Particles, std::optional<Bodies>> DemEngine::inOriginalOrder() const {
  std::pair<Particles, std::optional<Bodies>> out{particles(), bodies_};
  if (bodies_) reorder(*out.second, out.first, inversePermutation(bodyOrigin_), inversePermutation(origin_));
  else reorder(out.first, inversePermutation(origin_));
  return out;
}

void DemEngine::renumber() {
  if (!settings_.renumberSpheres) return;
  std::vector<std::uint32_t> order, bodyOrder;
  if (bodies_) {
    double rmax = 0.0;
    for (std::size_t i = fixedLead_; i < p_.size(); ++i) rmax = std::max(rmax, p_.radius[i]);
    // Cells of a neighbour's reach: finer would reorder on every jiggle, coarser mixes layers.
    order = bodyCellOrder(*bodies_, p_.size(), settings_.box, 2.0 * rmax + settings_.skin, bodyOrder);
  } else {
    // The cells of the build that follows, whose search then skips the earlier half of each
    // sphere's neighbour cells (NeighborList::buildCellOrder).
    order = list_.buildCellOrder(p_, fixedLead_);
  }
  if (std::is_sorted(order.begin(), order.end())) return;  // a sorted permutation is the identity
  if (bodies_) {
    reorder(*bodies_, p_, bodyOrder, order);
    reorderArray(bodyOrigin_, bodyOrder);
  } else {
    reorder(p_, order);
  }
  reorderArray(wallXi_, order);
  reorderArray(origin_, order);
  list_.renumber(order);
}

// Steps are counted from the list's build to the step under way (steps_ of them done before it).
double DemEngine::sinceListBuild(long step) const { return static_cast<double>(step - listBuiltStep_) * settings_.dt; }

// Whether the list needs a build, from part t's spheres [b, e) at step `step`, after their
// drift; the part's near test rides in the same pass over them when the partition is current.
bool DemEngine::partMoved(int t, int parts, std::size_t b, std::size_t e, long step) {
  if (settings_.nearSkin > 0.0 && !partitionStale(parts))
    return near_->listNeedsBuild(t, list_, p_, b, e, step, settings_.dt, settings_.nearSkin, sinceListBuild(step));
  return list_.needsBuild(p_, b, e, sinceListBuild(step));
}

void DemEngine::updateList() {
  if (!partMoved(0, 1, 0, p_.size(), steps_)) return;
  renumber();
  list_.build(p_);
  listBuiltStep_ = steps_;
}

void DemEngine::rebuildListInTeam(int me, int team) {
  if (settings_.renumberSpheres) {
#pragma omp single
    renumber();
  }
  list_.buildInTeam(p_, me, team);
}

void DemEngine::setGravity(const std::array<double, 3>& g) {
  const auto& old = settings_.gravity;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    p_.fx[i] += p_.mass[i] * (g[0] - old[0]);
    p_.fy[i] += p_.mass[i] * (g[1] - old[1]);
    p_.fz[i] += p_.mass[i] * (g[2] - old[2]);
  }
  if (bodies_)
    for (std::size_t b = 0; b < bodies_->size(); ++b) {
      bodies_->fx[b] += bodies_->mass[b] * (g[0] - old[0]);
      bodies_->fy[b] += bodies_->mass[b] * (g[1] - old[1]);
      bodies_->fz[b] += bodies_->mass[b] * (g[2] - old[2]);
    }
  settings_.gravity = g;
}

void DemEngine::checkTimeStep() {
  // The lightest pair is two of the smallest moving spheres (m_eff = m/2); a contact with a
  // fixed body or the wall (m_eff = m) lasts longer, so it never sets the limit.
  double mMin = 1e300;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (!p_.fixed(i)) mMin = std::min(mMin, 1.0 / p_.invMass[i]);  // the body's mass for a clump's sphere
  tcMin_ = mMin < 1e300 ? settings_.contact.contactTime(0.5 * mMin) : 1e300;
  if (settings_.dt > tcMin_ / 20.0) {
    std::ostringstream s;
    s << "time step dt = " << settings_.dt << " tau exceeds t_c/20 = " << tcMin_ / 20.0
      << " tau of the lightest pair (t_c = " << tcMin_ << " tau): use dt <= " << tcMin_ / 20.0;
    throw DemError(s.str());
  }
}

double DemEngine::kineticEnergy() const {
  double e = 0.0;
  if (bodies_) {
    const Bodies& B = *bodies_;
    for (std::size_t b = 0; b < B.size(); ++b) {
      const Vector3 w = angularVelocity(B.q[b], B.L[b], B.inertia[b]);
      e += 0.5 * B.mass[b] * (B.vx[b] * B.vx[b] + B.vy[b] * B.vy[b] + B.vz[b] * B.vz[b]) +
           0.5 * (w[0] * B.L[b][0] + w[1] * B.L[b][1] + w[2] * B.L[b][2]);
    }
    return e;  // the base does not move
  }
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.fixed(i)) continue;
    e += 0.5 * p_.mass[i] * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i]);
    if (p_.invInertia[i] > 0.0)
      e += 0.5 / p_.invInertia[i] * (p_.wx[i] * p_.wx[i] + p_.wy[i] * p_.wy[i] + p_.wz[i] * p_.wz[i]);
  }
  return e;
}

double DemEngine::elasticEnergy() const {
  const ContactLaw& law = settings_.contact;
  const Box& box = settings_.box;
  double e = 0.0;
  for (const auto& pr : list_.pairs()) {
    const std::size_t i = pr.i, j = pr.j;
    const double dx = Box::wrap(p_.x[j] - p_.x[i], box.Lx), dy = Box::wrap(p_.y[j] - p_.y[i], box.Ly),
                 dz = Box::wrap(p_.z[j] - p_.z[i], box.Lz);
    const double delta = p_.radius[i] + p_.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
    if (delta > 0.0) e += contactEnergy(law, delta, pr.xi);
  }
  if (settings_.wall)
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const double delta = settings_.wall->z0 - (p_.z[i] - p_.radius[i]);
      if (delta > 0.0 && !p_.fixed(i)) e += contactEnergy(law, delta, wallXi_[i]);
    }
  return e;
}


int DemEngine::forceParts() const {
  const bool parallel = maxThreads() > 1 && static_cast<long>(list_.pairs().size()) > settings_.parallelPairThreshold;
  return parallel ? maxThreads() : 1;
}

bool DemEngine::partitionStale(int parts) const {
  return partitionGeneration_ != list_.generation() || owned_.size() != static_cast<std::size_t>(parts) + 1 ||
         owned_.back() != p_.size() ||
         // setRecordContactForces(false) frees the slots the crossing pairs write into.
         (parts > 1 && pairForce_.size() != kContactSlot * list_.pairs().size());
}

long DemEngine::nearListBuilds() const { return near_ ? near_->builds() : 0; }

void DemEngine::partitionSpheres(int parts) {
  const auto& pairs = list_.pairs();
  const auto& firstAsI = list_.firstAsI();
  const std::size_t n = p_.size(), np = pairs.size();
  // Contiguous sphere ranges of given shares of the cost: a pair costs 1, or 3 when it touched at the
  // last evaluation (the contact law runs), a sphere 1 (its kicks). The spheres are numbered from
  // the bottom up (rained so, and renumbered in cell order at every list build when
  // DemSettings::renumberSpheres), so a range is a layer of the flow and few pairs reach into the next range.
  std::vector<double> cost(n + 1, 0.0);
  for (std::size_t s = 0; s < n; ++s) {
    double c = 1.0;
    for (std::uint32_t k = firstAsI[s]; k < firstAsI[s + 1]; ++k) c += pairs[k].touching ? 3.0 : 1.0;
    cost[s + 1] = cost[s] + c;
  }
  // The parts' shares of that cost: equal at first, then corrected from the times the parts'
  // threads measured since the last partition (PartBalance).
  if (!balance_) balance_ = std::make_unique<PartBalance>();
  if (balance_->parts() != parts) balance_->reset(parts);
  else balance_->update();
  owned_.assign(static_cast<std::size_t>(parts) + 1, 0);
  std::size_t s = 0;
  for (int t = 1; t < parts; ++t) {
    const double target = cost[n] * balance_->before(t);
    while (s < n && cost[s] < target) ++s;
    owned_[static_cast<std::size_t>(t)] = static_cast<std::uint32_t>(s);
  }
  owned_[static_cast<std::size_t>(parts)] = static_cast<std::uint32_t>(n);
  // The crossing pairs, part by part in pair order; part t's are evaluated by part t's thread,
  // which has their i's data in its cache and counts them in its cost above.
  crossing_.clear();
  crossingFirst_.assign(static_cast<std::size_t>(parts) + 1, 0);
  for (int t = 0; t < parts; ++t) {
    const std::uint32_t end = owned_[static_cast<std::size_t>(t) + 1];
    for (std::uint32_t k = firstAsI[owned_[static_cast<std::size_t>(t)]]; k < firstAsI[end]; ++k)
      if (pairs[k].j >= end) crossing_.push_back(k);
    crossingFirst_[static_cast<std::size_t>(t) + 1] = static_cast<std::uint32_t>(crossing_.size());
  }
  if (parts > 1) pairForce_.resize(kContactSlot * np);
  if (!gate_) gate_ = std::make_unique<PartGate>();
  gate_->resize(parts);
  if (!near_) near_ = std::make_unique<NearPairs>();
  near_->reset(parts, n);
  partitionGeneration_ = list_.generation();
}

// The pairs that reach from one part into a later one, [b, e) of their list: evaluated first,
// into their slots, so that the owner of j can add them before its own pairs (their place in
// the serial order).
void DemEngine::crossingForces(std::size_t b, std::size_t e, double& overlap, long& started) {
  ContactBatch batch(p_, settings_.box, settings_.contact, settings_.dt);
  PairHit hits[kBatchPairs];
  for (std::size_t c = b; c < e; c += kBatchPairs) {
    const int n = static_cast<int>(std::min<std::size_t>(kBatchPairs, e - c));
    batch.run(list_.pairs().data(), {&crossing_[c], 0}, n, kNoLimit, pairForce_.data(), true, hits, overlap, started);
  }
}

// A thread's parts' crossing pairs, each part's gate opened in `round` once they are in their slots.
void DemEngine::crossingShare(int me, int team, std::uint32_t round, double& overlap, long& started) {
  const int parts = static_cast<int>(owned_.size()) - 1;
  for (int t = me; t < parts; t += team) {
    crossingForces(crossingFirst_[static_cast<std::size_t>(t)], crossingFirst_[static_cast<std::size_t>(t) + 1], overlap, started);
    gate_->open(t, round);
  }
}

// Before a part's own spheres: the slots of every earlier part's crossing pairs (some of them
// reach into this part). With one part per thread a thread waits for the threads before it
// only; otherwise the team meets at the barrier.
void DemEngine::waitForEarlierParts(int me, int team, std::uint32_t round, int spins, SpinBarrier& barrier) const {
  const int parts = static_cast<int>(owned_.size()) - 1;
  if (team == parts) gate_->waitBefore(me, round, spins);
  else barrier.wait();
}

// Part t's spheres, in the serial loop's order: each starts from gravity plus the crossing pairs
// in which it is the j (slots of earlier parts, in pair order); then the pairs of each sphere as
// i in pair order, i's force and torque summed in registers, j's added in memory, a crossing
// pair's read from its slot. The list is sorted by i (and j > i), so every pair in which a sphere
// is the j comes before its own run: the operations on each sum are those of one thread, in the
// same order, hence bit-identical results for any number of parts.
void DemEngine::ownedForces(int t, long step, double& overlap, long& started) {
  const auto& g = settings_.gravity;
  auto& pairs = list_.pairs();
  const auto& firstAsI = list_.firstAsI();
  const auto& firstAsJ = list_.firstAsJ();
  const auto& asJ = list_.asJ();
  const std::uint32_t begin = owned_[static_cast<std::size_t>(t)], end = owned_[static_cast<std::size_t>(t) + 1];
  // The pairs whose i is before this part are those before its first own pair (the list is
  // sorted by i): the test reads no pair.
  const std::uint32_t kBegin = firstAsI[begin];
  for (std::uint32_t s = begin; s < end; ++s) {
    double fx = p_.mass[s] * g[0], fy = p_.mass[s] * g[1], fz = p_.mass[s] * g[2], tx = 0.0, ty = 0.0, tz = 0.0;
    const double r = p_.radius[s];
    for (std::uint32_t a = firstAsJ[s]; a < firstAsJ[s + 1]; ++a) {
      const std::uint32_t k = asJ[a];
      if (k >= kBegin) break;  // the rest are this part's own pairs
      if (!pairs[k].touching) continue;
      const double* f = &pairForce_[kContactSlot * k];
      fx += f[0]; fy += f[1]; fz += f[2];
      tx += -r * f[3]; ty += -r * f[4]; tz += -r * f[5];
    }
    p_.fx[s] = fx; p_.fy[s] = fy; p_.fz[s] = fz;
    p_.tx[s] = tx; p_.ty[s] = ty; p_.tz[s] = tz;
  }
  // Then the pairs of the part's spheres as i, a batch at a time; the forces of the pairs in
  // contact are added in pair order, i's and j's (a crossing pair's j is another part's).
  ContactBatch batch(p_, settings_.box, settings_.contact, settings_.dt);
  PairHit hits[kBatchPairs];
  // Either every pair of the part (in runs of the list) or its near pairs (NearPairs.hpp).
  const std::vector<std::uint32_t>* near =
      settings_.nearSkin > 0.0
          ? &near_->pairsOf(t, list_, p_, settings_.box, begin, end, step, settings_.dt, settings_.nearSkin)
          : nullptr;
  const std::uint32_t k0First = near ? 0 : firstAsI[begin], kEnd = near ? static_cast<std::uint32_t>(near->size()) : firstAsI[end];
  for (std::uint32_t k0 = k0First; k0 < kEnd; k0 += kBatchPairs) {
    const int n = static_cast<int>(std::min<std::uint32_t>(kBatchPairs, kEnd - k0));
    const PairSpan span = near ? PairSpan{near->data() + k0, 0} : PairSpan{nullptr, k0};
    const int nh = batch.run(pairs.data(), span, n, end, pairForce_.data(), false, hits, overlap, started);
    for (int h = 0; h < nh; ++h) {
      const Pair& pr = pairs[hits[h].pair];
      const std::size_t i = pr.i, j = pr.j;
      const double ri = p_.radius[i];
      const double* f = hits[h].force;
      const std::size_t st = hits[h].stride;
      const double f0 = f[0], f1 = f[st], f2 = f[2 * st], f3 = f[3 * st], f4 = f[4 * st], f5 = f[5 * st];
      p_.fx[i] -= f0; p_.fy[i] -= f1; p_.fz[i] -= f2;
      p_.tx[i] += -ri * f3; p_.ty[i] += -ri * f4; p_.tz[i] += -ri * f5;
      if (j < end) {
        const double rj = p_.radius[j];
        p_.fx[j] += f0; p_.fy[j] += f1; p_.fz[j] += f2;
        p_.tx[j] += -rj * f3; p_.ty[j] += -rj * f4; p_.tz[j] += -rj * f5;
      }
    }
  }
}

// Every pair's force into its slot (the recorded contact forces), then gathered per sphere: each
// sphere sums gravity, its pairs as j, then its own pairs as i, each in pair order, which is the
// serial order, so results are bit-identical for any thread count.
void DemEngine::slotForces(bool parallel, double& overlap, long& started) {
  const auto& g = settings_.gravity;
  auto& pairs = list_.pairs();
  const std::size_t n = p_.size(), np = pairs.size();
  pairForce_.resize(kContactSlot * np);
  touching_.resize(np);
  const long npl = static_cast<long>(np), nl = static_cast<long>(n);
  const auto& firstAsI = list_.firstAsI();
  const auto& firstAsJ = list_.firstAsJ();
  const auto& asJ = list_.asJ();
#pragma omp parallel if (parallel)
  {
    ContactBatch batch(p_, settings_.box, settings_.contact, settings_.dt);
    PairHit hits[kBatchPairs];
    const long batches = (npl + kBatchPairs - 1) / kBatchPairs;
#pragma omp for schedule(static) reduction(max : overlap) reduction(+ : started)
    for (long c = 0; c < batches; ++c) {
      const std::uint32_t k0 = static_cast<std::uint32_t>(c * kBatchPairs);
      const int len = static_cast<int>(std::min<long>(kBatchPairs, npl - c * kBatchPairs));
      batch.run(pairs.data(), {nullptr, k0}, len, kNoLimit, pairForce_.data(), true, hits, overlap, started);
      for (int m = 0; m < len; ++m) touching_[k0 + static_cast<std::uint32_t>(m)] = pairs[k0 + static_cast<std::uint32_t>(m)].touching ? 1 : 0;
    }
#pragma omp for schedule(static)
    for (long sl = 0; sl < nl; ++sl) {
      const std::size_t sp = static_cast<std::size_t>(sl);
      const double r = p_.radius[sp];
      double fx = p_.mass[sp] * g[0], fy = p_.mass[sp] * g[1], fz = p_.mass[sp] * g[2], tx = 0.0, ty = 0.0, tz = 0.0;
      for (std::uint32_t a = firstAsJ[sp]; a < firstAsJ[sp + 1]; ++a) {
        const std::size_t k = asJ[a];
        if (!touching_[k]) continue;
        const double* f = &pairForce_[kContactSlot * k];
        fx += f[0]; fy += f[1]; fz += f[2];
        tx += -r * f[3]; ty += -r * f[4]; tz += -r * f[5];
      }
      for (std::uint32_t k = firstAsI[sp]; k < firstAsI[sp + 1]; ++k) {
        if (!touching_[k]) continue;
        const double* f = &pairForce_[kContactSlot * static_cast<std::size_t>(k)];
        fx -= f[0]; fy -= f[1]; fz -= f[2];
        tx += -r * f[3]; ty += -r * f[4]; tz += -r * f[5];
      }
      p_.fx[sp] = fx; p_.fy[sp] = fy; p_.fz[sp] = fz;
      p_.tx[sp] = tx; p_.ty[sp] = ty; p_.tz[sp] = tz;
    }
  }
}

// The forces of the one-thread step and of the constructors' first evaluation: one part (a
// team's steps compute their parts in stepInTeam), or every pair into its slot when contact
// forces are recorded (on threads when the list is large).
void DemEngine::computeForces() {
  const std::size_t n = p_.size();
  double overlap = 0.0;
  long started = 0;
  if (recordContacts_) {
    slotForces(forceParts() > 1, overlap, started);
  } else {
    if (partitionStale(1)) partitionSpheres(1);
    ownedForces(0, steps_, overlap, started);
  }
  maxOverlapSeen_ = overlap;
  collisions_ += started;
  wallForces(0, n, maxOverlapSeen_);
}

// The base plane's contacts (a wall below the spheres, if the scene has one) of spheres [b, e):
// each sphere's own, added after its pair forces.
void DemEngine::wallForces(std::size_t b, std::size_t e, double& overlap) {
  if (!settings_.wall) return;
  const ContactLaw& law = settings_.contact;
  const TangentialConstants tc(law, settings_.dt);
  const double z0 = settings_.wall->z0;
  const Vec nrm{0.0, 0.0, 1.0};
  for (std::size_t i = b; i < e; ++i) {
    if (p_.fixed(i)) continue;
    const double delta = z0 - (p_.z[i] - p_.radius[i]);
    if (delta <= 0.0) {
      wallXi_[i] = {0.0, 0.0, 0.0};
      continue;
    }
    overlap = std::max(overlap, delta / (2.0 * p_.radius[i]));
    const Vec w{p_.wx[i], p_.wy[i], p_.wz[i]};
    const Vec vc = Vec{p_.vx[i], p_.vy[i], p_.vz[i]} + cross(w, (-p_.radius[i]) * nrm);
    const double vn = dot(vc, nrm);
    const double fn = law.kn * delta - law.normalDamping(p_.body.empty() ? p_.mass[i] : 1.0 / p_.invMass[i]) * vn;
    const Vec vt = vc - vn * nrm;
    auto& xi = wallXi_[i];
    Vec ft;
    cundallStrack(xi[0], xi[1], xi[2], nrm.x, nrm.y, nrm.z, 1.0, vt.x, vt.y, vt.z, fn, tc, ft.x, ft.y, ft.z);
    p_.fx[i] += ft.x; p_.fy[i] += ft.y; p_.fz[i] += fn + ft.z;
    const Vec t = cross((-p_.radius[i]) * nrm, ft);
    p_.tx[i] += t.x; p_.ty[i] += t.y; p_.tz[i] += t.z;
  }
}

void DemEngine::kickDrift(std::size_t b, std::size_t e) {
  granflow::dem::kickDrift(p_, b, e, settings_.dt, settings_.box.Lx, settings_.box.Ly, settings_.box.Lz);
}

bool DemEngine::kickCheck(std::size_t b, std::size_t e) {
  return granflow::dem::kickCheck(p_, b, e, settings_.dt, settings_.lossBelowZ);
}

void DemEngine::step() { run(1); }

void DemEngine::run(long steps) {
  for (long k = 0; k < steps;) {
    if (forceParts() > 1 && !recordContacts_) {
      k += stepInTeam(steps - k);
    } else {
      if (bodies_) stepBodies();
      else stepSpheres();
      ++k;
    }
  }
}

void DemEngine::stepSpheres() {
  const std::size_t n = p_.size();
  kickDrift(0, n);
  updateList();
  computeForces();
  const bool bad = kickCheck(0, n);
  time_ += settings_.dt;
  ++steps_;
  if (bad || maxOverlapSeen_ > settings_.maxOverlap) check();
}

// Up to `steps` steps in one parallel region. Spheres: each thread drifts, computes and kicks
// its own parts. Clumps: each thread drifts and kicks its range of bodies (equal counts), and
// computes the forces of its part of the spheres. The list update (and the new partition after a
// rebuild) is the team's, between waits. The operations on every sphere and body are those of
// the one-thread step, in the same order. A step has two barriers (after the drift: the rebuild
// verdict; at its end: the step's totals, which end the region early when a check fails; clumps
// two more, before the list check and before the gather to the bodies) and the crossing pairs'
// gate, all spinning (TeamSync.hpp). Returns the steps done.
long DemEngine::stepInTeam(long steps) {
  const int parts = forceParts();
  if (partitionStale(parts)) partitionSpheres(parts);
  // (At most 2^30 steps in one region, for the gate's 32-bit rounds.)
  steps = std::min(steps, 1L << 30);
  const std::uint32_t round0 = gate_->freshRounds(static_cast<std::uint32_t>(steps));
  const int spins = spinBudget(parts, cores());
  SpinBarrier barrier(parts, spins);
  StepTotals totals(parts);
  // A thread whose spheres moved beyond the skin sets the step's flag; two flags taking turns,
  // each cleared a step before its next use (after the barrier every thread's read of it precedes).
  std::atomic<bool> rebuildFlag[2] = {false, false};
  const std::size_t nb = bodies_ ? bodies_->size() : 0;
  const auto firstBody = [nb, parts](int t) { return nb * static_cast<std::size_t>(t) / static_cast<std::size_t>(parts); };
  long done = 0;
  double overlap = 0.0;
  long started = 0;
  bool bad = false;
#pragma omp parallel num_threads(parts)
  {
    const int team = teamSize(), me = threadIndex();
    // The runtime may give fewer threads than parts (OMP_THREAD_LIMIT, a nested region): the
    // barrier counts those it gave (the single's own barrier publishes it).
#pragma omp single
    barrier.setTeam(team);
    // The thread's busy time in the work its parts of the spheres set (spheres: drift, crossing
    // pairs, own spheres; clumps: the forces), handed to the balance before each rebuild's new
    // partition.
    const bool timed = team == parts;
    std::uint64_t busy = 0;
    for (long s = 0; s < steps; ++s) {
      std::atomic<bool>& rebuild = rebuildFlag[s & 1];
      std::uint64_t t0 = cycleStamp();
      bool moved = false;
      if (bodies_) {
        for (int t = me; t < parts; t += team) driftBodies(firstBody(t), firstBody(t + 1));
        barrier.wait();  // every sphere placed
        for (int t = me; t < parts; t += team) {
          const std::size_t b = owned_[static_cast<std::size_t>(t)], e = owned_[static_cast<std::size_t>(t) + 1];
          moved = moved || partMoved(t, parts, b, e, steps_ + s);
        }
      } else {
        for (int t = me; t < parts; t += team) {
          const std::size_t b = owned_[static_cast<std::size_t>(t)], e = owned_[static_cast<std::size_t>(t) + 1];
          kickDrift(b, e);
          moved = moved || partMoved(t, parts, b, e, steps_ + s);
        }
        busy += cycleStamp() - t0;
      }
      if (moved) rebuild.store(true, std::memory_order_relaxed);
      barrier.wait();
      if (me == 0) rebuildFlag[(s + 1) & 1].store(false, std::memory_order_relaxed);
      if (rebuild.load(std::memory_order_relaxed)) {
        if (timed) balance_->add(me, busy);  // (the rebuild's barriers publish it to the partition)
        busy = 0;
        rebuildListInTeam(me, team);
#pragma omp single
        {
          listBuiltStep_ = steps_ + s;
          if (partitionStale(parts)) partitionSpheres(parts);
        }
      }
      const std::uint32_t round = round0 + static_cast<std::uint32_t>(s);
      double ov = 0.0;
      long st = 0;
      bool failed = false;
      t0 = cycleStamp();
      crossingShare(me, team, round, ov, st);
      busy += cycleStamp() - t0;
      waitForEarlierParts(me, team, round, spins, barrier);
      t0 = cycleStamp();
      for (int t = me; t < parts; t += team) {
        const std::size_t b = owned_[static_cast<std::size_t>(t)], e = owned_[static_cast<std::size_t>(t) + 1];
        ownedForces(t, steps_ + s, ov, st);
        wallForces(b, e, ov);
        if (!bodies_) failed = kickCheck(b, e) || failed;
      }
      busy += cycleStamp() - t0;
      if (bodies_) {
        barrier.wait();  // every sphere's force, for the gather to the bodies
        for (int t = me; t < parts; t += team) failed = kickBodies(firstBody(t), firstBody(t + 1)) || failed;
      }
      totals.put(me, ov, st, failed);
      barrier.wait();
      double stepOverlap;
      long stepStarted;
      bool stepBad;
      totals.sum(stepOverlap, stepStarted, stepBad);
      if (me == 0) {
        done = s + 1;
        overlap = stepOverlap;
        started += stepStarted;
        bad = stepBad;
      }
      if (stepBad || stepOverlap > settings_.maxOverlap) break;  // every thread reads the same totals
    }
    if (timed) balance_->add(me, busy);
  }
  gate_->used(round0 + static_cast<std::uint32_t>(done));
  for (long s = 0; s < done; ++s) time_ += settings_.dt;  // as many additions as single steps make
  steps_ += done;
  if (bodies_) spheresBehind_ = true;  // their full-step velocities are placed when observed (syncSpheres)
  maxOverlapSeen_ = overlap;
  collisions_ += started;
  if (bad || maxOverlapSeen_ > settings_.maxOverlap) check();
  return done;
}

// Clumps: velocity Verlet for the centres of mass; for the orientations, half kicks of the
// space-frame angular momentum by the torque around a free rotation, exact for rods
// (symmetricFreeRotation) and NO_SQUISH for other bodies; the spheres placed from their bodies
// before the force evaluation and their forces gathered back after it.
// Bodies [b0, b1): the first half kick, the drift (kept in the periodic box), the free rotation
// and their spheres placed. Each body is independent of the others.
void DemEngine::driftBodies(std::size_t b0, std::size_t b1) {
  Bodies& B = *bodies_;
  const double dt = settings_.dt;
  const double Lx = settings_.box.Lx, Ly = settings_.box.Ly;
  kickDriftBodies(B, b0, b1, dt, Lx, Ly);
  // The free rotations kRotationLanes bodies at a time (a short last block repeats its last
  // body in the spare lanes, whose results are dropped): every lane computes as one body would.
  // Then their spheres placed from the block's new orientations (Bodies::placeSpheres' steps).
  RotationBlock block;
  for (std::size_t b = b0; b < b1; b += kRotationLanes) {
    const int lanes = static_cast<int>(std::min<std::size_t>(kRotationLanes, b1 - b));
    B.loadRotationBlock(b, lanes, block);
    if (rods_)
      symmetricFreeRotation(block, dt);  // exact; L comes back unchanged
    else
      freeRotation(block, dt);
    for (int j = 0; j < lanes; ++j) block.get(j, B.q[b + static_cast<std::size_t>(j)], B.L[b + static_cast<std::size_t>(j)]);
    B.placeFromBlock(b, lanes, block, rods_, p_, Lx, Ly);
  }
}

// Bodies [b0, b1): their spheres' forces gathered, the second half kick and the loss and
// finiteness checks; true if one failed.
bool DemEngine::kickBodies(std::size_t b0, std::size_t b1) {
  gatherToBodies(b0, b1);
  return kickCheckBodies(*bodies_, b0, b1, settings_.dt, settings_.lossBelowZ);
}

void DemEngine::stepBodies() {
  const std::size_t nb = bodies_->size();
  driftBodies(0, nb);
  updateList();
  computeForces();
  const bool bad = kickBodies(0, nb);
  spheresBehind_ = true;  // their full-step velocities are placed when observed (syncSpheres)
  time_ += settings_.dt;
  ++steps_;
  if (bad || maxOverlapSeen_ > settings_.maxOverlap) check();
}

void DemEngine::gatherToBodies(std::size_t b0, std::size_t b1) {
  if (rods_)
    bodies_->gatherRodForces(b0, b1, p_, rodCount_);
  else
    bodies_->gatherForces(b0, b1, p_, settings_.box.Lx, settings_.box.Ly);
}

void DemEngine::check() const {
  syncSpheres();
  if (maxOverlapSeen_ > settings_.maxOverlap) {
    std::ostringstream s;
    s << "overlap of " << maxOverlapSeen_ << " diameters exceeds the limit " << settings_.maxOverlap
      << " at step " << steps_ << ", t = " << time_ << " tau (stiffness too low or dt too large?)";
    throw DemError(s.str());
  }
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!p_.fixed(i) && p_.z[i] < settings_.lossBelowZ) {
      std::ostringstream s;
      s << "particle " << origin_[i] << " fell through the base (z = " << p_.z[i] << " d) at step " << steps_
        << ", t = " << time_ << " tau";
      throw DemError(s.str());
    }
    if (!std::isfinite(p_.x[i]) || !std::isfinite(p_.vx[i]) || !std::isfinite(p_.vz[i]) || !std::isfinite(p_.z[i])) {
      std::ostringstream s;
      s << "particle " << origin_[i] << " has a non-finite position or velocity at step " << steps_ << ", t = " << time_ << " tau";
      throw DemError(s.str());
    }
  }
}

}  // namespace granflow::dem
