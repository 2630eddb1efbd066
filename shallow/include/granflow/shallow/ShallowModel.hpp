#pragma once
// The semi-discrete shallow granular equations (paper Eqs. 5-6) in slope-aligned coordinates:
//   dh/dt + d(hu)/ds = 0
//   d(hu)/dt + d(alpha h u^2)/ds = g h cos(theta) (tan(theta) - mu_b sgn(u) - K dh/ds)
// on a topography theta(s), finite volumes with MUSCL reconstruction of (h, u) and an
// approximate Riemann solver at faces. Pressure uses each cell's own g' = K g cos(theta).
//
// Friction is split off (Mangeney-Castelnau et al. 2003): rhs() is the frictionless operator
// and applyFriction() the projection after each step,
//   q = q* max(0, 1 - dt mu_b N h / |q*|),   N = g cos(theta) (+ curvature u^2),
// which stops a cell exactly and never reverses it; Runge-Kutta stage values get the same
// projection over their stage time, so mass moves with frictional velocities within a step. mu_b is evaluated at the velocity of the
// start of the step, so a steady uniform flow (mu_b = tan theta) is preserved exactly rather
// than biased by the step's own acceleration. Cells at rest at the start of a step are held
// up to the law's static friction (mu_start for Pouliquen-Forterre).
//
// Rest states held by friction (Bouchut, Mangeney-Castelnau, Perthame & Vilotte 2003):
// friction at rest acts as an apparent topography that absorbs the free-surface jump it can
// hold. A face between two resting cells whose surface slope friction can hold,
//   |tan(theta_L,R) - K (h_R - h_L)/ds| <= mu_static   (for both neighbours' theta),
// is reconstructed as a lake at rest: it carries no mass and only each cell's own hydrostatic
// pressure. A plain HLL/Rusanov flux would diffuse h across such a pile; with this the pile
// keeps its shape exactly, and the projection removes the (friction-bounded) net force.
// The face classification is frozen over the stages of one step.
//
// The state vector is (h[0..n), q[0..n), V_out): V_out integrates the volume per unit width
// that left through the boundaries, so the discrete volume balance closes to round-off.
#include <functional>
#include <utility>
#include <vector>

#include "granflow/flowrule/FrictionLaw.hpp"
#include "granflow/shallow/Mesh.hpp"
#include "granflow/shallow/Reconstruction.hpp"
#include "granflow/shallow/RiemannSolver.hpp"
#include "granflow/shallow/Topography.hpp"

namespace granflow::shallow {

/// Outflow: zero gradient with the velocity clipped so nothing enters; Wall: reflecting;
/// Periodic; Inflow: a given state (h, q) in the ghost cells.
enum class BoundaryKind { Outflow, Wall, Periodic, Inflow };

struct Boundary {
  BoundaryKind kind = BoundaryKind::Outflow;
  /// Inflow only: the state (h, q) fed at time t.
  std::function<void(double t, double& h, double& q)> inflow;
};

struct ModelParameters {
  double gravity = 9.81;            ///< m/s^2
  double alpha = 1.0;               ///< momentum shape factor
  double K = 1.0;                   ///< earth-pressure coefficient
  double particleDiameter = 1e-3;   ///< d in m: the friction law sees h/d
  bool curvature = false;           ///< centripetal term in the basal normal stress
  /// Velocities are desingularised below this depth, u = 2hq/(h^2 + max(h^2, eps^2)); it is
  /// not a film: dry cells keep h = 0 exactly.
  double velocityEpsilon = 1e-8;    ///< m
  /// Stick condition: a cell slower than Fr = stickFroude whose driving impulse over the step
  /// static friction can hold is stopped. Without it a slow cell can slide for ever on the
  /// intermediate branch of Pouliquen-Forterre while the HLL diffusion cancels its advection.
  double stickFroude = 1e-2;
};

struct SpatialScheme {
  RiemannSolver flux = hllFlux;
  Limiter limiter = Limiter::Minmod;
};

/// u = 2 h q / (h^2 + max(h^2, eps^2)), 0 where dry: the velocity of a cell (a select, not a
/// branch, so that loops over cells vectorise).
inline double desingularisedVelocity(double h, double q, double eps) {
  const double u = 2.0 * h * q / (h * h + std::max(h * h, eps * eps));
  return h <= 0.0 ? 0.0 : u;
}

class ShallowModel {
 public:
  ShallowModel(const Mesh& mesh, const Topography& topography, const flowrule::FrictionLaw& friction,
               const ModelParameters& parameters, const SpatialScheme& scheme, Boundary left,
               Boundary right);

  /// 2 n + 1: h, q per cell and the boundary outflow volume.
  int size() const { return 2 * mesh_.cells + 1; }
  const Mesh& mesh() const { return mesh_; }
  const ModelParameters& parameters() const { return params_; }
  const flowrule::FrictionLaw& friction() const { return friction_; }
  double cosTheta(int i) const { return cos_[static_cast<std::size_t>(i + kGhost)]; }
  double sinTheta(int i) const { return sin_[static_cast<std::size_t>(i + kGhost)]; }

  /// Classifies cells at rest and friction-held faces for the next step. Call on the
  /// initial state; applyFriction() calls it after every step.
  void prepare(double t, const double* U);
  /// The frictionless operator dU/dt at time t (stage states included).
  void rhs(double t, const double* U, double* dUdt);
  /// Basal friction over a step dt by projection, then prepare() for the next step.
  void applyFriction(double t, double dt, double* U);
  /// The projection alone, for Runge-Kutta stage values (the rest classification of the
  /// step is kept).
  void applyFrictionImpulse(double dt, double* U) const;
  /// Friction as a smooth right-hand side, for the regularised methods: writes dq/dt =
  /// -mu_b(h, |u|) N h u / sqrt(u^2 + eps^2) and dh/dt = 0 (eps in m/s).
  void regularisedFriction(const double* U, double* dUdt, double eps) const;
  /// Regularised methods never have q = 0 exactly: switch the rest/held-face classification
  /// off for them (on by default).
  void setRestClassification(bool on) { classify_ = on; }
  /// Largest |alpha u| + c over the cells (m/s; u + 2c next to a dry cell).
  double maxWaveSpeed(const double* U) const;
  /// The explicit step: (speed + a dt) dt <= cfl ds with the largest wave speed and a, the
  /// bound on the acceleration of material within the step (gravity along the bed plus the
  /// pressure gradient, g |sin theta| + K g cos theta |dh/ds|, over wet cells), in one pass.
  /// Without a, material starting from rest (speed ~ 0) gets a step that it outruns.
  /// `fallback` when no cell is wet.
  double stableStep(const double* U, double cfl, double fallback) const;
  double velocity(double h, double q) const { return desingularisedVelocity(h, q, params_.velocityEpsilon); }
  /// The cells that may hold material, [begin, end). Outside it every cell is dry in every
  /// state the integrator holds, so each per-cell loop runs over this range (a step's own
  /// loops and the integrator's vector operations over the work range within it); results are
  /// those of the full sweep, bit for bit. The range only grows: a cell that dries keeps its place, so no vector can hold a
  /// stale value outside it.
  struct CellRange {
    int begin = 0, end = 0;
  };
  const CellRange& activeRange() const { return active_; }
  /// Prepares U at time t over the whole mesh (as prepare()), then, tracking on, starts the
  /// range as the wet cells of U with a margin of kActiveMargin cells; prepare() widens it
  /// whenever material comes within that margin of its ends.
  /// For the explicit projection methods only: a face between two dry cells is held for
  /// every stage of a step (prepare), so a step moves material into the next cell at most.
  /// Periodic and inflow boundaries keep the full range. Off: the range is the whole mesh.
  void trackActiveRange(bool on, double t, const double* U);
  /// Cells kept between the wet cells and the ends of the active range: one suffices (the
  /// test with 0 fails); 8 leaves room should a scheme ever reach further within a step.
  static constexpr int kActiveMargin = 8;

  /// The cells a step updates, [begin, end): the active range less the settled cells at its
  /// ends (prepare()). A settled cell is at rest with its four nearest faces (i - 1 to i + 2)
  /// held and a net force that its static friction holds with room to spare (a relative
  /// 1e-9). No mass crosses a held face, so over the step its depth and both neighbours'
  /// stay what they are; its frictionless dq/dt, which depends on those three depths alone,
  /// is then the same at every stage, and every projection sets its q back to 0. Leaving it
  /// out of the step (rhs, the projection and the integrator's vector operations) therefore
  /// changes no bit of any state (tested), and the held part of a deposit costs only
  /// prepare()'s classification. rhs() writes dU/dt inside this range only; the range holds
  /// still within a step. Without settled skipping it is the active range.
  const CellRange& workRange() const { return work_; }
  /// Settled cells leave the work range (fixed-step projection methods only: an error
  /// estimate would see their frictionless q). Off by default; prepare() applies it.
  void setSettledSkipping(bool on) { skipSettled_ = on; }

  /// Cells with q = 0 exactly at the start of the current step.
  bool atRest(int i) const { return rest_[static_cast<std::size_t>(i + kGhost)] != 0; }
  int heldFaces() const;

  /// Ghost cells at each end of the internal (extended) arrays.
  static constexpr int kGhost = 2;

 private:
  /// Copies U's cells in `range` (and the boundary ghosts) into the extended arrays, with
  /// their velocities.
  void fillGhosts(double t, const double* U, const CellRange& range);
  /// prepare() for a U that differs from the state the last prepare() saw in the cells of
  /// `changed` alone: the per-cell and per-face classification is redone there (and in cells
  /// the active range gains), the rest is kept.
  void prepareChanged(double t, const double* U, CellRange changed);
  /// The work range: the active range from each end inwards to its first unsettled cell.
  /// Only cells within two of `changed` can have changed their status (settled() reads
  /// cells i - 2 .. i + 2), so each scan starts there.
  void updateWorkRange(const CellRange& changed);
  bool settled(int i) const;
  double cellWaveSpeed(const ConstStateView& s, int i) const;
  double cellAcceleration(const ConstStateView& s, int i) const;
  /// Widens the active range so that the wet cells of U stay kActiveMargin cells inside it.
  void growActiveRange(const double* U);
  /// The extended-array entries [begin, end) that `range` covers, the boundary ghosts
  /// included where it reaches an end of the mesh.
  std::pair<std::size_t, std::size_t> extendedOf(const CellRange& range) const;
  /// Basal normal stress per unit density and depth: g cos(theta) (+ curvature u^2), >= 0.
  double basalNormal(std::size_t e, double u) const {
    const double n = params_.gravity * cos_[e] + (params_.curvature ? curvature_[e] * u * u : 0.0);
    return n > 0.0 ? n : 0.0;
  }

  Mesh mesh_;
  const flowrule::FrictionLaw& friction_;
  ModelParameters params_;
  SpatialScheme scheme_;
  Boundary left_, right_;
  // Extended arrays (n + 4, ghosts included).
  std::vector<double> cos_, sin_, tan_, gPrime_, curvature_;
  std::vector<double> h_, q_, u_, hm_, hp_, um_, up_;
  bool classify_ = true;
  bool tracking_ = false;
  bool skipSettled_ = false;
  CellRange active_, work_;
  std::vector<char> rest_;
  std::vector<double> uStart_, qStart_;  // per cell, at the start of the step
  // Static friction of each wet cell at its depth at the start of the step: a cell whose
  // depth has not changed since (every cell of a held pile) reuses it at each stage.
  std::vector<double> hStart_, muStaticStart_;
  double muStaticAt(int i, double h) const {
    const std::size_t c = static_cast<std::size_t>(i);
    return h == hStart_[c] ? muStaticStart_[c] : friction_.muStatic(h / params_.particleDiameter);
  }
  // The friction projection's moving cells (applyFrictionImpulse's scratch): their index, basal
  // state, normal stress factor and friction coefficient, evaluated in one muBatch call.
  mutable std::vector<int> movingCell_;
  mutable std::vector<flowrule::BasalState> movingState_;
  mutable std::vector<double> movingNormal_, movingMu_;
  // Faces 0..n.
  std::vector<char> held_;
  std::vector<double> mass_, momL_, momR_;
  // Each cell's CFL wave speed and acceleration bound (stableStep's scratch).
  mutable std::vector<double> boundSpeed_, boundAccel_;
};

}  // namespace granflow::shallow
