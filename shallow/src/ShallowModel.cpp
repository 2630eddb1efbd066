#include "granflow/shallow/ShallowModel.hpp"

#include <algorithm>
#include <cmath>

#include "granflow/shallow/ShallowError.hpp"
#include "FluxKernels.hpp"

namespace granflow::shallow {

ShallowModel::ShallowModel(const Mesh& mesh, const Topography& topo, const flowrule::FrictionLaw& friction,
                           const ModelParameters& p, const SpatialScheme& scheme, Boundary left, Boundary right)
    : mesh_(mesh), friction_(friction), params_(p), scheme_(scheme), left_(std::move(left)), right_(std::move(right)) {
  if (mesh.cells < 4) throw ShallowError("mesh: needs at least 4 cells");
  if (!(mesh.ds > 0.0)) throw ShallowError("mesh: cell size must be > 0");
  if (!(p.K > 0.0) || !(p.alpha >= 1.0) || !(p.gravity > 0.0) || !(p.particleDiameter > 0.0))
    throw ShallowError("model: needs K > 0, alpha >= 1, g > 0, d > 0");
  if ((left_.kind == BoundaryKind::Periodic) != (right_.kind == BoundaryKind::Periodic))
    throw ShallowError("boundaries: periodic must be set on both sides");
  if ((left_.kind == BoundaryKind::Inflow && !left_.inflow) || (right_.kind == BoundaryKind::Inflow && !right_.inflow))
    throw ShallowError("boundaries: an inflow boundary needs its state function");
  const std::size_t ne = static_cast<std::size_t>(mesh.cells + 2 * kGhost);
  for (auto* v : {&cos_, &sin_, &tan_, &gPrime_, &curvature_, &h_, &q_, &u_, &hm_, &hp_, &um_, &up_})
    v->assign(ne, 0.0);
  rest_.assign(ne, 1);
  uStart_.assign(static_cast<std::size_t>(mesh.cells), 0.0);
  qStart_.assign(static_cast<std::size_t>(mesh.cells), 0.0);
  hStart_.assign(static_cast<std::size_t>(mesh.cells), 0.0);
  muStaticStart_.assign(static_cast<std::size_t>(mesh.cells), 0.0);
  held_.assign(static_cast<std::size_t>(mesh.cells + 1), 0);
  boundSpeed_.assign(static_cast<std::size_t>(mesh.cells), 0.0);
  boundAccel_.assign(static_cast<std::size_t>(mesh.cells), 0.0);
  for (auto* v : {&mass_, &momL_, &momR_}) v->assign(static_cast<std::size_t>(mesh.cells + 1), 0.0);
  active_ = work_ = {0, mesh.cells};
  for (std::size_t e = 0; e < ne; ++e) {
    const int i = std::clamp(static_cast<int>(e) - kGhost, 0, mesh.cells - 1);
    const double s = mesh.center(i);
    const double th = topo.theta(s);
    cos_[e] = std::cos(th);
    sin_[e] = std::sin(th);
    tan_[e] = std::tan(th);
    gPrime_[e] = p.K * p.gravity * cos_[e];
    curvature_[e] = topo.curvature(s);
  }
}

namespace {
// One cell's formulas, shared by the per-cell functions and the vectorised loops; selects, not
// branches, so that those loops vectorise.

/// A held face's momentum flux on one side: that side's own hydrostatic pressure g' h^2 / 2.
inline double heldPressure(double gPrime, double h) { return 0.5 * gPrime * h * h; }

/// A cell's frictionless dq/dt: the momentum fluxes through its faces (from its left face's
/// right side to its right face's left side) and gravity along the bed.
inline double momentumRate(double momLeftOfRightFace, double momRightOfLeftFace, double inv, double g, double sinTheta,
                           double h) {
  return -(momLeftOfRightFace - momRightOfLeftFace) * inv + g * sinTheta * h;
}

/// The CFL wave speed |alpha u| + k c: k = 2 next to a dry cell (where HLL's front runs at
/// u + 2c), else 1 (a number, not a flag: the vectoriser rejects a select of a passed bool).
inline double cflWaveSpeed(double h, double u, double gPrime, double alpha, double k) {
  return std::fabs(alpha * u) + k * soundSpeed({h, u}, FluxParameters{gPrime, alpha});
}

/// The acceleration bound g |sin theta| + g' max |dh| / ds from the neighbours' depths.
inline double accelerationBound(double h, double hl, double hr, double sinTheta, double gPrime, double g, double ds) {
  const double grad = std::max(std::fabs(h - hl), std::fabs(hr - h)) / ds;
  return g * std::fabs(sinTheta) + gPrime * grad;
}
}  // namespace

void ShallowModel::fillGhosts(double t, const double* U, const CellRange& range) {
  const int n = mesh_.cells;
  const ConstStateView s(U, n);
  for (int i = range.begin; i < range.end; ++i) {
    h_[static_cast<std::size_t>(i + kGhost)] = s.h[i];
    q_[static_cast<std::size_t>(i + kGhost)] = s.q[i];
  }
  auto side = [&](const Boundary& b, bool isLeft) {
    for (int g = 0; g < kGhost; ++g) {
      const int ghost = isLeft ? kGhost - 1 - g : n + kGhost + g;
      const int mirror = isLeft ? kGhost + g : n + kGhost - 1 - g;
      const int periodic = isLeft ? n + kGhost - 1 - g : kGhost + g;
      const std::size_t ge = static_cast<std::size_t>(ghost);
      switch (b.kind) {
        case BoundaryKind::Outflow: {
          // Zero gradient, but never inflow: a copied velocity pointing into the domain would
          // feed it from outside (the top of a slope would become a source).
          const std::size_t edge = static_cast<std::size_t>(isLeft ? kGhost : n + kGhost - 1);
          h_[ge] = h_[edge];
          q_[ge] = isLeft ? std::min(q_[edge], 0.0) : std::max(q_[edge], 0.0);
          break;
        }
        case BoundaryKind::Wall:
          h_[ge] = h_[static_cast<std::size_t>(mirror)];
          q_[ge] = -q_[static_cast<std::size_t>(mirror)];
          break;
        case BoundaryKind::Periodic:
          h_[ge] = h_[static_cast<std::size_t>(periodic)];
          q_[ge] = q_[static_cast<std::size_t>(periodic)];
          break;
        case BoundaryKind::Inflow:
          b.inflow(t, h_[ge], q_[ge]);
          break;
      }
    }
  };
  side(left_, true);
  side(right_, false);
  const auto [eb, ee] = extendedOf(range);
  for (std::size_t e = eb; e < ee; ++e) u_[e] = velocity(h_[e], q_[e]);
}

std::pair<std::size_t, std::size_t> ShallowModel::extendedOf(const CellRange& range) const {
  const int n = mesh_.cells;
  const std::size_t b = range.begin == 0 ? 0 : static_cast<std::size_t>(range.begin + kGhost);
  const std::size_t e = range.end == n ? static_cast<std::size_t>(n + 2 * kGhost) : static_cast<std::size_t>(range.end + kGhost);
  return {b, std::max(b, e)};
}

void ShallowModel::trackActiveRange(bool on, double t, const double* U) {
  const int n = mesh_.cells;
  auto local = [](const Boundary& b) { return b.kind == BoundaryKind::Outflow || b.kind == BoundaryKind::Wall; };
  tracking_ = on && local(left_) && local(right_);
  // A full pass first, so that every internal array holds U's values outside the range too.
  active_ = {0, n};
  prepare(t, U);
  if (!tracking_) return;
  const ConstStateView s(U, n);
  int lo = n, hi = -1;
  for (int i = 0; i < n; ++i)
    if (s.h[i] != 0.0 || s.q[i] != 0.0) {
      lo = std::min(lo, i);
      hi = i;
    }
  active_ = hi < 0 ? CellRange{0, 0} : CellRange{std::max(0, lo - kActiveMargin), std::min(n, hi + 1 + kActiveMargin)};
  updateWorkRange(active_);
}

void ShallowModel::growActiveRange(const double* U) {
  if (!tracking_) return;
  const int n = mesh_.cells;
  const ConstStateView s(U, n);
  auto wet = [&](int i) { return s.h[i] != 0.0 || s.q[i] != 0.0; };
  const int lowEnd = std::min(active_.end, active_.begin + kActiveMargin);
  for (int i = active_.begin; i < lowEnd; ++i)
    if (wet(i)) {
      active_.begin = std::max(0, i - kActiveMargin);
      break;
    }
  const int highEnd = std::max(active_.begin, active_.end - kActiveMargin);
  for (int i = active_.end - 1; i >= highEnd; --i)
    if (wet(i)) {
      active_.end = std::min(n, i + 1 + kActiveMargin);
      break;
    }
}

void ShallowModel::prepare(double t, const double* U) { prepareChanged(t, U, CellRange{0, mesh_.cells}); }

void ShallowModel::prepareChanged(double t, const double* U, CellRange changed) {
  const CellRange before = active_;
  growActiveRange(U);
  // Cells the range gains are new to the classification (the hull: growth is rare).
  if (active_.begin < before.begin) changed.begin = active_.begin;
  if (active_.end > before.end) changed.end = active_.end;
  changed = {std::max(changed.begin, active_.begin), std::min(changed.end, active_.end)};
  if (changed.end < changed.begin) changed.end = changed.begin;
  fillGhosts(t, U, changed);
  const auto [eb, ee] = extendedOf(changed);
  for (std::size_t e = eb; e < ee; ++e) rest_[e] = classify_ && q_[e] == 0.0 ? 1 : 0;
  const double d = params_.particleDiameter;
  for (int i = changed.begin; i < changed.end; ++i) {
    const std::size_t c = static_cast<std::size_t>(i), e = c + kGhost;
    uStart_[c] = u_[e];
    qStart_[c] = q_[e];
    hStart_[c] = h_[e];
    muStaticStart_[c] = h_[e] > 0.0 ? h_[e] / d : 0.0;  // h/d here, mu_static just below
  }
  if (changed.end > changed.begin) {
    double* m = muStaticStart_.data() + changed.begin;
    friction_.muStaticBatch(m, static_cast<std::size_t>(changed.end - changed.begin), m);
    for (int i = changed.begin; i < changed.end; ++i)
      if (!(h_[static_cast<std::size_t>(i) + kGhost] > 0.0)) muStaticStart_[static_cast<std::size_t>(i)] = 0.0;
  }
  // The faces of the changed cells (a face between two unchanged cells keeps its verdict).
  for (int j = changed.begin; j <= changed.end; ++j) {
    const std::size_t l = static_cast<std::size_t>(j + kGhost - 1), r = l + 1;
    held_[static_cast<std::size_t>(j)] = 0;
    if (!classify_ || !rest_[l] || !rest_[r]) continue;
    const double hl = h_[l], hr = h_[r];
    if (hl <= 0.0 && hr <= 0.0) { held_[static_cast<std::size_t>(j)] = 1; continue; }
    // The cells' static friction from above; a ghost cell's is evaluated here.
    auto muOf = [&](int cell, double h) {
      return cell >= 0 && cell < mesh_.cells ? muStaticStart_[static_cast<std::size_t>(cell)] : friction_.muStatic(h / d);
    };
    double muStatic = 1e300;
    if (hl > 0.0) muStatic = std::min(muStatic, muOf(j - 1, hl));
    if (hr > 0.0) muStatic = std::min(muStatic, muOf(j, hr));
    // Tested with each neighbour's own slope: then the limited slope inside every cell that
    // only has held faces also passes, so the projection removes the whole net force there.
    const double gradient = params_.K * (hr - hl) / mesh_.ds;
    const bool held = std::fabs(tan_[l] - gradient) <= muStatic && std::fabs(tan_[r] - gradient) <= muStatic;
    held_[static_cast<std::size_t>(j)] = held ? 1 : 0;
  }
  updateWorkRange(changed);
}

bool ShallowModel::settled(int i) const {
  const int n = mesh_.cells;
  if (i < 1 || i > n - 2) return false;  // its four nearest faces must be inside the mesh
  const std::size_t f = static_cast<std::size_t>(i), e = f + kGhost;
  // A held face has both its cells at rest, so cells i - 2 .. i + 2 have q = 0.
  if (!held_[f - 1] || !held_[f] || !held_[f + 1] || !held_[f + 2]) return false;
  // The step would write +0 (a projection's 0, or h + -0): a -0 must take part to become +0.
  const double h = h_[e];
  if (std::signbit(q_[e]) || std::signbit(h)) return false;
  if (h == 0.0) return true;  // dry between dry or held cells: no flux, no gravity
  // The frictionless dq/dt of rhs() with both faces held (each side's own pressure), by its
  // own formulas, against the projection's bound mu_static N h at u = 0.
  const double sh = limitedSlope(scheme_.limiter, h_[e] - h_[e - 1], h_[e + 1] - h_[e]);
  const double hm = h - 0.5 * sh, hp = h + 0.5 * sh;
  const double force = momentumRate(heldPressure(gPrime_[e], hp), heldPressure(gPrime_[e], hm), 1.0 / mesh_.ds,
                                    params_.gravity, sin_[e], h);
  // The margin covers the rounding of the stage sums and of the projection's dt.
  return std::fabs(force) <= (1.0 - 1e-9) * muStaticStart_[f] * basalNormal(e, 0.0) * h;
}

void ShallowModel::updateWorkRange(const CellRange& changed) {
  if (!skipSettled_ || !classify_) {
    work_ = active_;
    return;
  }
  // Outside the old work range every cell of the active range was settled; a cell more than
  // two from the changed ones still is.
  const CellRange old = work_;
  work_ = {std::max(active_.begin, std::min(old.begin, changed.begin - 2)),
           std::min(active_.end, std::max(old.end, changed.end + 2))};
  if (old.end <= old.begin || work_.end < work_.begin) work_ = active_;  // nothing to start from
  while (work_.begin < work_.end && settled(work_.begin)) ++work_.begin;
  while (work_.end > work_.begin && settled(work_.end - 1)) --work_.end;
}

int ShallowModel::heldFaces() const {
  // Faces outside the active range lie between dry cells at rest: held whenever faces are classified.
  const int inside = active_.end - active_.begin + 1;
  const int outside = classify_ ? mesh_.cells + 1 - inside : 0;
  return outside + static_cast<int>(std::count(held_.begin() + active_.begin, held_.begin() + active_.end + 1, 1));
}

namespace {
// The loops of the right-hand side, as functions whose restrict parameters promise the compiler
// that the arrays do not overlap (restrict locals are not honoured), so that they vectorise;
// their bodies are selects, not branches.

/// MUSCL: the face values of h and u in extended cells [lo, hi] from limited slopes.
template <Limiter L>
void reconstruct(const double* __restrict h, const double* __restrict u, double* __restrict hm, double* __restrict hp,
                 double* __restrict um, double* __restrict up, std::size_t lo, std::size_t hi) {
  for (std::size_t c = lo; c <= hi; ++c) {
    const double sh = limitedSlopeOf<L>(h[c] - h[c - 1], h[c + 1] - h[c]);
    const double su = limitedSlopeOf<L>(u[c] - u[c - 1], u[c + 1] - u[c]);
    hm[c] = h[c] - 0.5 * sh;
    hp[c] = h[c] + 0.5 * sh;
    // No velocity where there is no material.
    um[c] = hm[c] > 0.0 ? u[c] - 0.5 * su : 0.0;
    up[c] = hp[c] > 0.0 ? u[c] + 0.5 * su : 0.0;
  }
}

/// The numerical fluxes at faces [lo, hi] (face f between extended cells f + kGhost - 1 and
/// f + kGhost), each side's momentum flux carrying its own pressure g' h^2 / 2.
template <class Flux>
void faceFluxes(Flux flux, const double* __restrict hp, const double* __restrict up, const double* __restrict hm,
                const double* __restrict um, const double* __restrict gPrime, const char* __restrict held, double alpha,
                double* __restrict mass, double* __restrict momL, double* __restrict momR, std::size_t lo,
                std::size_t hi) {
  for (std::size_t f = lo; f <= hi; ++f) {
    const std::size_t l = f + ShallowModel::kGhost - 1, r = l + 1;
    const FaceState L{hp[l], up[l]}, R{hm[r], um[r]};
    const FluxParameters fp{0.5 * (gPrime[l] + gPrime[r]), alpha};
    const FaceFlux F = flux(L, R, fp);
    // A held face: lake at rest on the apparent topography, no mass, each side's own pressure.
    const bool still = held[f] != 0;
    mass[f] = still ? 0.0 : F.mass;
    momL[f] = still ? heldPressure(gPrime[l], L.h) : F.momentum + 0.5 * (gPrime[l] - fp.gPrime) * L.h * L.h;
    momR[f] = still ? heldPressure(gPrime[r], R.h) : F.momentum + 0.5 * (gPrime[r] - fp.gPrime) * R.h * R.h;
  }
}

/// dU/dt of cells [lo, hi): flux differences and gravity along the bed.
void cellUpdate(const double* __restrict mass, const double* __restrict momL, const double* __restrict momR,
                const double* __restrict sinTheta, const double* __restrict h, double inv, double g, double* __restrict dh,
                double* __restrict dq, std::size_t lo, std::size_t hi) {
  for (std::size_t i = lo; i < hi; ++i) {
    const std::size_t e = i + ShallowModel::kGhost;
    dh[i] = -(mass[i + 1] - mass[i]) * inv;
    dq[i] = momentumRate(momL[i + 1], momR[i], inv, g, sinTheta[e], h[e]);
  }
}
}  // namespace

void ShallowModel::rhs(double t, const double* U, double* dUdt) {
  const int n = mesh_.cells;
  fillGhosts(t, U, work_);
  // Only faces next to material carry a flux (a dry cell between dry or wet neighbours
  // reconstructs h = 0 at its faces), so the work is limited to the wet range of the extended
  // arrays and one cell around it; the rest of dU/dt is zero. The results are those of the full
  // sweep, bit for bit.
  const int ne = n + 2 * kGhost;
  int eLo = ne, eHi = -1;
  const auto [eb, ee] = extendedOf(work_);
  // The first and last entries with material, searched from each end: the wet cells lie within
  // a few cells of the range's ends, so neither search crosses the interior.
  for (int e = static_cast<int>(eb); e < static_cast<int>(ee); ++e)
    if (h_[static_cast<std::size_t>(e)] != 0.0) {  // a round-off negative depth counts as material
      eLo = e;
      break;
    }
  for (int e = static_cast<int>(ee) - 1; e >= eLo; --e)
    if (h_[static_cast<std::size_t>(e)] != 0.0) {
      eHi = e;
      break;
    }
  StateView d(dUdt, n);
  if (eHi < 0) {
    std::fill(dUdt, dUdt + 2 * n + 1, 0.0);
    return;
  }
  // MUSCL: limited slopes of h and u in the cells next to those faces.
  withLimiter(scheme_.limiter, [&](auto limiter) {
    reconstruct<limiter.value>(h_.data(), u_.data(), hm_.data(), hp_.data(), um_.data(), up_.data(),
                               static_cast<std::size_t>(std::max(1, eLo - 1)), static_cast<std::size_t>(std::min(ne - 2, eHi + 1)));
  });
  // Faces j between extended cells l = j + kGhost - 1 and l + 1, for l in [eLo - 1, eHi].
  const int jLo = std::max(0, eLo - kGhost), jHi = std::min(n, eHi - kGhost + 1);
  for (int j = work_.begin; j <= work_.end; ++j) {
    if (j >= jLo && j <= jHi) continue;
    const std::size_t f = static_cast<std::size_t>(j);
    mass_[f] = momL_[f] = momR_[f] = 0.0;
  }
  kernels::withRiemannSolver(scheme_.flux, [&](auto flux) {
    faceFluxes(flux, hp_.data(), up_.data(), hm_.data(), um_.data(), gPrime_.data(), held_.data(), params_.alpha,
               mass_.data(), momL_.data(), momR_.data(), static_cast<std::size_t>(jLo), static_cast<std::size_t>(jHi));
  });
  cellUpdate(mass_.data(), momL_.data(), momR_.data(), sin_.data(), h_.data(), 1.0 / mesh_.ds, params_.gravity, d.h, d.q,
             static_cast<std::size_t>(work_.begin), static_cast<std::size_t>(work_.end));
  dUdt[2 * n] = mass_[static_cast<std::size_t>(n)] - mass_[0];
  if (left_.kind == BoundaryKind::Periodic) dUdt[2 * n] = 0.0;
}

void ShallowModel::applyFriction(double t, double dt, double* U) {
  applyFrictionImpulse(dt, U);
  prepareChanged(t, U, work_);  // the step changed the cells of its work range alone
}

void ShallowModel::applyFrictionImpulse(double dt, double* U) const {
  const int n = mesh_.cells;
  StateView s(U, n);
  const double g = params_.gravity, d = params_.particleDiameter;
  const std::size_t span = static_cast<std::size_t>(std::max(0, work_.end - work_.begin));
  if (movingCell_.size() < span) {
    movingCell_.resize(span);
    movingState_.resize(span);
    movingNormal_.resize(span);
    movingMu_.resize(span);
  }
  // Each cell's impulse depends on that cell alone: the cells at rest and the sticking ones
  // first, the moving ones gathered and their friction evaluated in one call, then applied.
  const auto impulse = [&](int i, double mu, double normal) {
    const double q = s.q[i];
    const double reduction = dt * mu * normal * s.h[i];
    s.q[i] = std::fabs(q) <= reduction ? 0.0 : q - std::copysign(reduction, q);
  };
  std::size_t moving = 0;
  for (int i = work_.begin; i < work_.end; ++i) {  // a settled cell's q is 0: no impulse
    const std::size_t e = static_cast<std::size_t>(i + kGhost);
    if (!(s.h[i] > 0.0)) {  // dry (a negative round-off depth is removed)
      s.h[i] = 0.0;
      s.q[i] = 0.0;
      continue;
    }
    const double q = s.q[i];
    if (q == 0.0) continue;
    const double h = s.h[i];
    const double u = uStart_[static_cast<std::size_t>(i)];
    const double normal = basalNormal(e, u);
    if (rest_[e]) {
      impulse(i, muStaticAt(i, h), normal);
      continue;
    }
    const double froude = std::fabs(u) / std::sqrt(g * h);
    if (froude < params_.stickFroude && std::fabs(q - qStart_[static_cast<std::size_t>(i)]) <= dt * muStaticAt(i, h) * normal * h) {
      s.q[i] = 0.0;  // stick
      continue;
    }
    movingCell_[moving] = i;
    movingState_[moving] = {h / d, froude, cos_[e]};
    movingNormal_[moving] = normal;
    ++moving;
  }
  friction_.muBatch(movingState_.data(), moving, movingMu_.data());
  for (std::size_t k = 0; k < moving; ++k) impulse(movingCell_[k], movingMu_[k], movingNormal_[k]);
}

void ShallowModel::regularisedFriction(const double* U, double* dUdt, double eps) const {
  const int n = mesh_.cells;
  const ConstStateView s(U, n);
  StateView d(dUdt, n);
  const double g = params_.gravity, dp = params_.particleDiameter;
  for (int i = 0; i < n; ++i) {
    d.h[i] = 0.0;
    const double h = s.h[i];
    if (!(h > 0.0)) { d.q[i] = 0.0; continue; }
    const std::size_t e = static_cast<std::size_t>(i + kGhost);
    const double u = velocity(h, s.q[i]);
    const double normal = basalNormal(e, u);
    const double mu = friction_.mu({h / dp, std::fabs(u) / std::sqrt(g * h), cos_[e]});
    d.q[i] = -mu * normal * h * u / std::sqrt(u * u + eps * eps);
  }
  dUdt[2 * n] = 0.0;
}

namespace {
// Next to a dry cell the HLL front speed is u + 2c: the CFL bound (and with it h >= 0) must
// hold for that speed too.
bool atFront(const ConstStateView& s, int i, int n) {
  return (i == 0 || !(s.h[i - 1] > 0.0)) || (i == n - 1 || !(s.h[i + 1] > 0.0));
}
}  // namespace

double ShallowModel::cellAcceleration(const ConstStateView& s, int i) const {
  const int n = mesh_.cells;
  const std::size_t e = static_cast<std::size_t>(i + kGhost);
  const double hl = i > 0 ? s.h[i - 1] : s.h[i], hr = i < n - 1 ? s.h[i + 1] : s.h[i];
  return accelerationBound(s.h[i], hl, hr, sin_[e], gPrime_[e], params_.gravity, mesh_.ds);
}

double ShallowModel::cellWaveSpeed(const ConstStateView& s, int i) const {
  const std::size_t e = static_cast<std::size_t>(i + kGhost);
  return cflWaveSpeed(s.h[i], velocity(s.h[i], s.q[i]), gPrime_[e], params_.alpha, atFront(s, i, mesh_.cells) ? 2.0 : 1.0);
}

double ShallowModel::maxWaveSpeed(const double* U) const {
  const ConstStateView s(U, mesh_.cells);
  double a = 0.0;
  for (int i = active_.begin; i < active_.end; ++i)
    if (s.h[i] > 0.0) a = std::max(a, cellWaveSpeed(s, i));
  return a;
}

namespace {
/// cellWaveSpeed and cellAcceleration of cells i in [lo, hi), all with both neighbours in the
/// mesh, into speed[i] and accel[i] (0 where dry), in a loop that vectorises (a running maximum
/// would not: the compiler does not reduce a select). sinTheta and gPrime are the extended
/// arrays (cell i at i + kGhost).
void interiorBounds(const double* __restrict h, const double* __restrict q, const double* __restrict sinTheta,
                    const double* __restrict gPrime, double alpha, double g, double eps, double ds, std::size_t lo,
                    std::size_t hi, double* __restrict speed, double* __restrict accel) {
  for (std::size_t i = lo; i < hi; ++i) {
    const std::size_t e = i + ShallowModel::kGhost;
    const double hc = h[i];
    const bool front = !(h[i - 1] > 0.0) || !(h[i + 1] > 0.0);
    const double a = cflWaveSpeed(hc, desingularisedVelocity(hc, q[i], eps), gPrime[e], alpha, front ? 2.0 : 1.0);
    const double b = accelerationBound(hc, h[i - 1], h[i + 1], sinTheta[e], gPrime[e], g, ds);
    const bool wet = hc > 0.0;
    speed[i] = wet ? a : 0.0;
    accel[i] = wet ? b : 0.0;
  }
}
}  // namespace

double ShallowModel::stableStep(const double* U, double cfl, double fallback) const {
  const int n = mesh_.cells;
  const ConstStateView s(U, n);
  double speed = 0.0, accel = 0.0;
  auto edgeCell = [&](int i) {
    if (!(s.h[i] > 0.0)) return;
    speed = std::max(speed, cellWaveSpeed(s, i));
    accel = std::max(accel, cellAcceleration(s, i));
  };
  // The mesh's end cells (their neighbour differs) one by one, the rest in one loop.
  const int lo = std::max(active_.begin, 1), hi = std::min(active_.end, n - 1);
  if (active_.begin == 0 && active_.end > 0) edgeCell(0);
  if (lo < hi) {
    interiorBounds(s.h, s.q, sin_.data(), gPrime_.data(), params_.alpha, params_.gravity, params_.velocityEpsilon,
                   mesh_.ds, static_cast<std::size_t>(lo), static_cast<std::size_t>(hi), boundSpeed_.data(),
                   boundAccel_.data());
    // Both bounds are >= 0, so a dry cell's 0 changes neither maximum.
    for (std::size_t i = static_cast<std::size_t>(lo); i < static_cast<std::size_t>(hi); ++i) {
      speed = std::max(speed, boundSpeed_[i]);
      accel = std::max(accel, boundAccel_[i]);
    }
  }
  if (active_.end == n && n - 1 >= std::max(active_.begin, 1)) edgeCell(n - 1);
  const double reach = cfl * mesh_.ds;
  return accel > 0.0 ? 2.0 * reach / (speed + std::sqrt(speed * speed + 4.0 * accel * reach))
         : speed > 0.0 ? reach / speed
                       : fallback;
}

}  // namespace granflow::shallow
