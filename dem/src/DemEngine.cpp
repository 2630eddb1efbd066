#include "granflow/dem/DemEngine.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

namespace granflow::dem {
namespace {
int maxThreads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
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

// Tangential spring update (Cundall-Strack): rotate the stored spring into the current
// tangent plane keeping its length, add v_t dt, cap by Coulomb. Returns the tangential force
// on the body the normal points to. Inlined into the pair loop. The projection uses the
// separation d and 1/|d|^2, not the unit normal, so this chain does not wait for the normal
// part's square root (the loop is bound by the latency of one contact's chain).
[[gnu::always_inline]] inline Vec tangential(std::array<double, 3>& store, Vec d, double invDist2, Vec vt, double fnMag,
                                             const ContactLaw& law, double dt) {
  Vec xi{store[0], store[1], store[2]};
  const double len2 = dot(xi, xi);
  if (len2 > 0.0) {
    xi = xi - (dot(xi, d) * invDist2) * d;
    const double rotated2 = dot(xi, xi);
    if (rotated2 > 0.0) {
      // Length kept: xi *= sqrt(len2 / rotated2). The spring turns little in one step, so the
      // ratio is 1 + eps with eps tiny; below 1e-4 the cubic series is exact to round-off
      // (error < 4e-18) and saves the square root.
      const double eps = len2 / rotated2 - 1.0;
      const double keep = eps < 1e-4 ? 1.0 + eps * (0.5 - eps * (0.125 - 0.0625 * eps)) : std::sqrt(1.0 + eps);
      xi = keep * xi;
    }
  }
  xi = xi + dt * vt;
  Vec ft = (-law.kt) * xi - law.ct * vt;
  const double ft2 = dot(ft, ft);
  const double limit = law.mu * std::fabs(fnMag);
  if (ft2 > limit * limit) {
    ft = (limit / std::sqrt(ft2)) * ft;
    xi = (-1.0 / law.kt) * (ft + law.ct * vt);
  }
  store = {xi.x, xi.y, xi.z};
  return ft;
}

}  // namespace

DemEngine::DemEngine(Particles particles, const DemSettings& settings)
    : p_(std::move(particles)), settings_(settings), list_(settings.box, settings.skin) {
  wallXi_.assign(p_.size(), {0.0, 0.0, 0.0});
  checkTimeStep();
  list_.build(p_);
  computeForces();
}

DemEngine::DemEngine(Particles particles, Bodies bodies, const DemSettings& settings)
    : p_(std::move(particles)), settings_(settings), list_(settings.box, settings.skin), bodies_(std::move(bodies)) {
  wallXi_.assign(p_.size(), {0.0, 0.0, 0.0});
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (!p_.fixed(i) && (p_.body.size() != p_.size() || p_.body[i] < 0))
      throw DemError("clump engine: moving particle " + std::to_string(i) + " belongs to no body (free spheres and clumps do not mix yet)");
  checkTimeStep();
  for (std::size_t b = 0; b < bodies_->size(); ++b) bodies_->placeSpheres(b, p_, settings_.box.Lx, settings_.box.Ly);
  list_.build(p_);
  computeForces();
  gatherToBodies();
}

DemEngine::DemEngine(const EngineState& st, const DemSettings& settings)
    : p_(st.particles), settings_(settings), list_(settings.box, settings.skin), wallXi_(st.wallXi), bodies_(st.bodies) {
  checkTimeStep();
  list_.restore(st.pairs, st.listX0, st.listY0, st.listZ0, st.listRebuilds);
  time_ = st.time;
  maxOverlapSeen_ = st.maxOverlapSeen;
  steps_ = st.steps;
  collisions_ = st.collisions;
}

void DemEngine::syncSpheres() const {
  if (!spheresBehind_) return;
  for (std::size_t b = 0; b < bodies_->size(); ++b) bodies_->placeSpheres(b, p_, settings_.box.Lx, settings_.box.Ly);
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
  st.wallXi = wallXi_;
  st.bodies = bodies_;
  st.time = time_;
  st.maxOverlapSeen = maxOverlapSeen_;
  st.steps = steps_;
  st.collisions = collisions_;
  return st;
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
    if (delta > 0.0)
      e += 0.5 * law.kn * delta * delta +
           0.5 * law.kt * (pr.xi[0] * pr.xi[0] + pr.xi[1] * pr.xi[1] + pr.xi[2] * pr.xi[2]);
  }
  if (settings_.wall)
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const double delta = settings_.wall->z0 - (p_.z[i] - p_.radius[i]);
      if (delta > 0.0 && !p_.fixed(i)) e += 0.5 * law.kn * delta * delta;
    }
  return e;
}

void DemEngine::computeForces() {
  const std::size_t n = p_.size();
  const auto& g = settings_.gravity;
  for (std::size_t i = 0; i < n; ++i) {
    p_.fx[i] = p_.mass[i] * g[0];
    p_.fy[i] = p_.mass[i] * g[1];
    p_.fz[i] = p_.mass[i] * g[2];
    p_.tx[i] = p_.ty[i] = p_.tz[i] = 0.0;
  }
  const ContactLaw& law = settings_.contact;
  const Box& box = settings_.box;
  const double dt = settings_.dt;
  auto& pairs = list_.pairs();
  const bool restitutionDamping = law.damping == DampingForm::Restitution;
  const double twoZetaSqrtKn = 2.0 * law.zeta() * std::sqrt(law.kn);  // c_n = 2 zeta sqrt(m_eff k_n)
  const Particles& P = p_;
  // What the contact law reads of one sphere.
  struct Side {
    double x, y, z, r, vx, vy, vz, wx, wy, wz;
  };
  auto load = [&P](std::size_t k) __attribute__((always_inline)) -> Side {
    return {P.x[k], P.y[k], P.z[k], P.radius[k], P.vx[k], P.vy[k], P.vz[k], P.wx[k], P.wy[k], P.wz[k]};
  };
  // One pair: fills out[6] = force on j and n x F_t (the torques are -r_i and -r_j times it)
  // and returns whether the spheres touch; overlap is raised to delta / smaller diameter where that is larger.
  // Sphere j is read field by field where needed: two thirds of the list's pairs are not in
  // contact in dense flow (skin 0.1 d), and for them only the position and radius are loaded.
  auto evaluate = [&](Pair& pr, const Side& a, std::size_t j, double* out, double& overlap) __attribute__((always_inline)) -> bool {
    const Vec d{Box::wrap(P.x[j] - a.x, box.Lx), Box::wrap(P.y[j] - a.y, box.Ly), Box::wrap(P.z[j] - a.z, box.Lz)};
    const double dist2 = dot(d, d);
    const double ri = a.r, rj = P.radius[j], rsum = ri + rj;
    if (dist2 >= rsum * rsum) {
      pr.xi = {0.0, 0.0, 0.0};  // not in contact: the spring is released
      pr.touching = false;
      return false;
    }
    // 1/|d|^2 and |d| side by side (both from dist2) rather than 1/|d| after the square root.
    const double invDist2 = 1.0 / dist2;
    const double dist = std::sqrt(dist2);
    const double delta = rsum - dist;
    const double smaller = 2.0 * std::min(ri, rj);
    if (delta > overlap * smaller) overlap = delta / smaller;  // divides only for a new maximum
    const Vec nrm = (dist * invDist2) * d;  // from i to j
    // Contact-point velocity of j relative to i: v_j - v_i - (r_j w_j + r_i w_i) x n.
    const Vec wsum{rj * P.wx[j] + ri * a.wx, rj * P.wy[j] + ri * a.wy, rj * P.wz[j] + ri * a.wz};
    const Vec vc = Vec{P.vx[j] - a.vx, P.vy[j] - a.vy, P.vz[j] - a.vz} - cross(wsum, nrm);
    const double vn = dot(vc, nrm);
    const double cn = restitutionDamping ? twoZetaSqrtKn * pr.sqrtMEff : pr.mEff * law.gammaN;
    const double fn = law.kn * delta - cn * vn;  // not clamped (as LAMMPS)
    const Vec vt = vc - vn * nrm;
    const Vec ft = tangential(pr.xi, d, invDist2, vt, fn, law, dt);
    const Vec f = fn * nrm + ft;  // on j
    // Torques r_i n x (-F_t) on i and (-r_j n) x F_t on j.
    const Vec nxf = cross(nrm, ft);
    out[0] = f.x; out[1] = f.y; out[2] = f.z;
    out[3] = nxf.x; out[4] = nxf.y; out[5] = nxf.z;
    return true;
  };
  const std::size_t np = pairs.size();
  double overlap = 0.0;
  long started = 0;
  // One thread: the serial loop below (register sums, no slots) is the fastest.
  const bool parallel = maxThreads() > 1 && static_cast<long>(np) > settings_.parallelPairThreshold;
  if (!parallel && !recordContacts_) {
    // Serial, in pair order. The list is sorted by i (and j > i), so the pairs of one i form a
    // run: i's state is loaded once and its force and torque summed in registers, starting from
    // the stored value (every pair in which i is the j comes before the run). The operations on
    // each sum are those of the gather below in the same order, hence bit-identical results.
    std::size_t k = 0;
    while (k < np) {
      const std::size_t i = pairs[k].i;
      const Side a = load(i);
      double fxi = p_.fx[i], fyi = p_.fy[i], fzi = p_.fz[i], txi = p_.tx[i], tyi = p_.ty[i], tzi = p_.tz[i];
      for (; k < np && pairs[k].i == i; ++k) {
        Pair& pr = pairs[k];
        const std::size_t j = pr.j;
        const bool was = pr.touching;
        double f[kContactSlot];
        if (!evaluate(pr, a, j, f, overlap)) continue;
        started += was ? 0 : 1;
        pr.touching = true;
        const double rj = P.radius[j];
        p_.fx[j] += f[0]; p_.fy[j] += f[1]; p_.fz[j] += f[2];
        fxi -= f[0]; fyi -= f[1]; fzi -= f[2];
        txi += -a.r * f[3]; tyi += -a.r * f[4]; tzi += -a.r * f[5];
        p_.tx[j] += -rj * f[3]; p_.ty[j] += -rj * f[4]; p_.tz[j] += -rj * f[5];
      }
      p_.fx[i] = fxi; p_.fy[i] = fyi; p_.fz[i] = fzi;
      p_.tx[i] = txi; p_.ty[i] = tyi; p_.tz[i] = tzi;
    }
  } else {
    // Per-pair slots (kept when contact forces are recorded), then gathered per sphere: each
    // sphere sums gravity, its pairs as j, then its own pairs as i, each in pair order, which
    // is the order of the serial path, so results are bit-identical for any thread count.
    pairForce_.resize(kContactSlot * np);
    touching_.resize(np);
    const long npl = static_cast<long>(np), nl = static_cast<long>(n);
    const auto& firstAsI = list_.firstAsI();
    const auto& firstAsJ = list_.firstAsJ();
    const auto& asJ = list_.asJ();
#pragma omp parallel if (parallel)
    {
#pragma omp for schedule(static) reduction(max : overlap) reduction(+ : started)
      for (long k = 0; k < npl; ++k) {
        const std::size_t kk = static_cast<std::size_t>(k);
        Pair& pr = pairs[kk];
        const bool was = pr.touching;
        double* out = &pairForce_[kContactSlot * kk];
        touching_[kk] = 0;
        if (!evaluate(pr, load(pr.i), pr.j, out, overlap)) continue;
        started += was ? 0 : 1;
        pr.touching = true;
        touching_[kk] = 1;
      }
#pragma omp for schedule(static)
      for (long sl = 0; sl < nl; ++sl) {
        const std::size_t sp = static_cast<std::size_t>(sl);
        const double r = P.radius[sp];
        double fx = p_.fx[sp], fy = p_.fy[sp], fz = p_.fz[sp], tx = 0.0, ty = 0.0, tz = 0.0;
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
  maxOverlapSeen_ = overlap;
  collisions_ += started;
  if (settings_.wall) {
    const double z0 = settings_.wall->z0;
    const Vec nrm{0.0, 0.0, 1.0};
    for (std::size_t i = 0; i < n; ++i) {
      if (p_.fixed(i)) continue;
      const double delta = z0 - (p_.z[i] - p_.radius[i]);
      if (delta <= 0.0) {
        wallXi_[i] = {0.0, 0.0, 0.0};
        continue;
      }
      maxOverlapSeen_ = std::max(maxOverlapSeen_, delta / (2.0 * p_.radius[i]));
      const Vec w{p_.wx[i], p_.wy[i], p_.wz[i]};
      const Vec vc = Vec{p_.vx[i], p_.vy[i], p_.vz[i]} + cross(w, (-p_.radius[i]) * nrm);
      const double vn = dot(vc, nrm);
      const double fn = law.kn * delta - law.normalDamping(p_.body.empty() ? p_.mass[i] : 1.0 / p_.invMass[i]) * vn;
      const Vec vt = vc - vn * nrm;
      const Vec ft = tangential(wallXi_[i], nrm, 1.0, vt, fn, law, dt);
      p_.fx[i] += ft.x; p_.fy[i] += ft.y; p_.fz[i] += fn + ft.z;
      const Vec t = cross((-p_.radius[i]) * nrm, ft);
      p_.tx[i] += t.x; p_.ty[i] += t.y; p_.tz[i] += t.z;
    }
  }
}

void DemEngine::step() {
  if (bodies_) {
    stepBodies();
    return;
  }
  const double dt = settings_.dt, h = 0.5 * dt;
  const std::size_t n = p_.size();
  const double Lx = settings_.box.Lx, Ly = settings_.box.Ly, Lz = settings_.box.Lz;
  // Keep positions inside the periodic box. A particle moves far less than L in one step, so
  // one conditional shift suffices (std::floor is a library call on baseline x86-64).
  auto into = [](double& v, double L) {
    if (L <= 0.0) return;
    if (v >= L) v -= L;
    else if (v < 0.0) v += L;
  };
  const long nl = static_cast<long>(n);
  for (long il = 0; il < nl; ++il) {
    const std::size_t i = static_cast<std::size_t>(il);
    const double im = p_.invMass[i], ii = p_.invInertia[i];
    p_.vx[i] += h * p_.fx[i] * im; p_.vy[i] += h * p_.fy[i] * im; p_.vz[i] += h * p_.fz[i] * im;
    p_.wx[i] += h * p_.tx[i] * ii; p_.wy[i] += h * p_.ty[i] * ii; p_.wz[i] += h * p_.tz[i] * ii;
    p_.x[i] += dt * p_.vx[i]; p_.y[i] += dt * p_.vy[i]; p_.z[i] += dt * p_.vz[i];
    into(p_.x[i], Lx);
    into(p_.y[i], Ly);
    into(p_.z[i], Lz);
  }
  list_.update(p_);
  computeForces();
  // Second half kick, with the loss and finiteness checks folded in (one pass over memory).
  const double lossZ = settings_.lossBelowZ;
  bool bad = false;
  for (long il = 0; il < nl; ++il) {
    const std::size_t i = static_cast<std::size_t>(il);
    const double im = p_.invMass[i], ii = p_.invInertia[i];
    p_.vx[i] += h * p_.fx[i] * im; p_.vy[i] += h * p_.fy[i] * im; p_.vz[i] += h * p_.fz[i] * im;
    p_.wx[i] += h * p_.tx[i] * ii; p_.wy[i] += h * p_.ty[i] * ii; p_.wz[i] += h * p_.tz[i] * ii;
    // !(a > b) is true for NaN as well; a non-finite value makes the sum non-finite.
    const double probe = p_.x[i] + p_.z[i] + p_.vx[i] + p_.vz[i];
    bad = bad || (p_.z[i] < lossZ && im > 0.0) || !(std::fabs(probe) < 1e300);
  }
  time_ += dt;
  ++steps_;
  if (bad || maxOverlapSeen_ > settings_.maxOverlap) check();
}

// Clumps: velocity Verlet for the centres of mass, NO_SQUISH for the orientations (half kicks of
// the space-frame angular momentum by the torque around a free rotation), the spheres placed
// from their bodies before the force evaluation and their forces gathered back after it.
void DemEngine::stepBodies() {
  Bodies& B = *bodies_;
  const double dt = settings_.dt, h = 0.5 * dt;
  const double Lx = settings_.box.Lx, Ly = settings_.box.Ly;
  for (std::size_t b = 0; b < B.size(); ++b) {
    const double im = B.invMass[b];
    B.vx[b] += h * B.fx[b] * im; B.vy[b] += h * B.fy[b] * im; B.vz[b] += h * B.fz[b] * im;
    for (int k = 0; k < 3; ++k) B.L[b][static_cast<std::size_t>(k)] += h * B.torque[b][static_cast<std::size_t>(k)];
    B.x[b] += dt * B.vx[b]; B.y[b] += dt * B.vy[b]; B.z[b] += dt * B.vz[b];
    if (Lx > 0.0) B.x[b] = B.x[b] >= Lx ? B.x[b] - Lx : B.x[b] < 0.0 ? B.x[b] + Lx : B.x[b];
    if (Ly > 0.0) B.y[b] = B.y[b] >= Ly ? B.y[b] - Ly : B.y[b] < 0.0 ? B.y[b] + Ly : B.y[b];
    freeRotation(B.q[b], B.L[b], B.inertia[b], dt);
    B.placeSpheres(b, p_, Lx, Ly);
  }
  list_.update(p_);
  computeForces();
  gatherToBodies();
  bool bad = false;
  for (std::size_t b = 0; b < B.size(); ++b) {
    const double im = B.invMass[b];
    B.vx[b] += h * B.fx[b] * im; B.vy[b] += h * B.fy[b] * im; B.vz[b] += h * B.fz[b] * im;
    for (int k = 0; k < 3; ++k) B.L[b][static_cast<std::size_t>(k)] += h * B.torque[b][static_cast<std::size_t>(k)];
    const double probe = B.x[b] + B.z[b] + B.vx[b] + B.vz[b] + B.L[b][1];
    bad |= B.z[b] < settings_.lossBelowZ || !(std::fabs(probe) < 1e300);
  }
  spheresBehind_ = true;  // their full-step velocities are placed when observed (syncSpheres)
  time_ += dt;
  ++steps_;
  if (bad || maxOverlapSeen_ > settings_.maxOverlap) check();
}

void DemEngine::gatherToBodies() {
  Bodies& B = *bodies_;
  const double Lx = settings_.box.Lx, Ly = settings_.box.Ly;
  for (std::size_t b = 0; b < B.size(); ++b) {
    double F[3] = {0.0, 0.0, 0.0}, T[3] = {0.0, 0.0, 0.0};
    for (std::uint32_t k = 0; k < B.count[b]; ++k) {
      const std::size_t i = B.first[b] + k;
      const double rx = Box::wrap(p_.x[i] - B.x[b], Lx), ry = Box::wrap(p_.y[i] - B.y[b], Ly), rz = p_.z[i] - B.z[b];
      F[0] += p_.fx[i]; F[1] += p_.fy[i]; F[2] += p_.fz[i];
      T[0] += ry * p_.fz[i] - rz * p_.fy[i] + p_.tx[i];
      T[1] += rz * p_.fx[i] - rx * p_.fz[i] + p_.ty[i];
      T[2] += rx * p_.fy[i] - ry * p_.fx[i] + p_.tz[i];
    }
    B.fx[b] = F[0]; B.fy[b] = F[1]; B.fz[b] = F[2];
    B.torque[b] = {T[0], T[1], T[2]};
  }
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
      s << "particle " << i << " fell through the base (z = " << p_.z[i] << " d) at step " << steps_
        << ", t = " << time_ << " tau";
      throw DemError(s.str());
    }
    if (!std::isfinite(p_.x[i]) || !std::isfinite(p_.vx[i]) || !std::isfinite(p_.vz[i]) || !std::isfinite(p_.z[i])) {
      std::ostringstream s;
      s << "particle " << i << " has a non-finite position or velocity at step " << steps_ << ", t = " << time_ << " tau";
      throw DemError(s.str());
    }
  }
}

}  // namespace granflow::dem
