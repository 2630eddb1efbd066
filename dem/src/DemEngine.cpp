#include "granflow/dem/DemEngine.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace granflow::dem {
namespace {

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
// on the body the normal points to.
Vec tangential(std::array<double, 3>& store, Vec n, Vec vt, double fnMag, const ContactLaw& law, double dt) {
  Vec xi{store[0], store[1], store[2]};
  const double len = std::sqrt(dot(xi, xi));
  xi = xi - dot(xi, n) * n;
  const double len2 = std::sqrt(dot(xi, xi));
  if (len2 > 0.0) xi = (len / len2) * xi;
  xi = xi + dt * vt;
  Vec ft = (-law.kt) * xi - law.ct * vt;
  const double ftMag = std::sqrt(dot(ft, ft));
  const double limit = law.mu * std::fabs(fnMag);
  if (ftMag > limit) {
    ft = (limit / ftMag) * ft;
    xi = (-1.0 / law.kt) * (ft + law.ct * vt);
  }
  store = {xi.x, xi.y, xi.z};
  return ft;
}

}  // namespace

DemEngine::DemEngine(Particles particles, const DemSettings& settings)
    : p_(std::move(particles)), settings_(settings), list_(settings.box, settings.skin) {
  const std::size_t n = p_.size();
  wallXi_.assign(n, {0.0, 0.0, 0.0});
  // The lightest pair is two of the smallest moving spheres (m_eff = m/2); a contact with a
  // fixed body or the wall (m_eff = m) lasts longer, so it never sets the limit.
  double mMin = 1e300;
  for (std::size_t i = 0; i < n; ++i)
    if (!p_.fixed(i)) mMin = std::min(mMin, p_.mass[i]);
  tcMin_ = mMin < 1e300 ? settings.contact.contactTime(0.5 * mMin) : 1e300;
  if (settings.dt > tcMin_ / 20.0) {
    std::ostringstream s;
    s << "time step dt = " << settings.dt << " tau exceeds t_c/20 = " << tcMin_ / 20.0
      << " tau of the lightest pair (t_c = " << tcMin_ << " tau): use dt <= " << tcMin_ / 20.0;
    throw DemError(s.str());
  }
  list_.build(p_);
  computeForces();
}

double DemEngine::kineticEnergy() const {
  double e = 0.0;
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
  // Pair forces in parallel into per-pair slots, then gathered in pair order: the result is
  // bit-identical for any thread count (no floating-point reduction depends on scheduling).
  auto& pairs = list_.pairs();
  const bool restitutionDamping = law.damping == DampingForm::Restitution;
  const double twoZetaSqrtKn = 2.0 * law.zeta() * std::sqrt(law.kn);  // c_n = 2 zeta sqrt(m_eff k_n)
  const long np = static_cast<long>(pairs.size());
  pairForce_.resize(static_cast<std::size_t>(9 * np));
  double overlap = 0.0;
  long started = 0;
#pragma omp parallel for schedule(static) reduction(max : overlap) reduction(+ : started) if (np > settings_.parallelPairThreshold)
  for (long k = 0; k < np; ++k) {
    Pair& pr = pairs[static_cast<std::size_t>(k)];
    double* out = &pairForce_[static_cast<std::size_t>(9 * k)];
    const std::size_t i = pr.i, j = pr.j;
    const Vec d{Box::wrap(p_.x[j] - p_.x[i], box.Lx), Box::wrap(p_.y[j] - p_.y[i], box.Ly),
                Box::wrap(p_.z[j] - p_.z[i], box.Lz)};
    const double dist2 = dot(d, d);
    const double rsum = p_.radius[i] + p_.radius[j];
    if (dist2 >= rsum * rsum) {
      pr.xi = {0.0, 0.0, 0.0};  // not in contact: the spring is released
      pr.touching = false;
      for (int c = 0; c < 9; ++c) out[c] = 0.0;
      continue;
    }
    if (!pr.touching) ++started;
    pr.touching = true;
    const double dist = std::sqrt(dist2);
    const double delta = rsum - dist;
    overlap = std::max(overlap, delta / (2.0 * std::min(p_.radius[i], p_.radius[j])));
    const Vec nrm = (1.0 / dist) * d;  // from i to j
    const Vec wi{p_.wx[i], p_.wy[i], p_.wz[i]}, wj{p_.wx[j], p_.wy[j], p_.wz[j]};
    const Vec vc = Vec{p_.vx[j] - p_.vx[i], p_.vy[j] - p_.vy[i], p_.vz[j] - p_.vz[i]} +
                   cross(wj, (-p_.radius[j]) * nrm) - cross(wi, p_.radius[i] * nrm);
    const double vn = dot(vc, nrm);
    const double mEff = 1.0 / (p_.invMass[i] + p_.invMass[j]);
    const double cn = restitutionDamping ? twoZetaSqrtKn * std::sqrt(mEff) : mEff * law.gammaN;
    const double fn = law.kn * delta - cn * vn;  // not clamped (as LAMMPS)
    const Vec vt = vc - vn * nrm;
    const Vec ft = tangential(pr.xi, nrm, vt, fn, law, dt);
    const Vec f = fn * nrm + ft;  // on j
    const Vec tj = cross((-p_.radius[j]) * nrm, ft), ti = cross(p_.radius[i] * nrm, (-1.0) * ft);
    out[0] = f.x; out[1] = f.y; out[2] = f.z;
    out[3] = ti.x; out[4] = ti.y; out[5] = ti.z;
    out[6] = tj.x; out[7] = tj.y; out[8] = tj.z;
  }
  maxOverlapSeen_ = overlap;
  collisions_ += started;
  for (long k = 0; k < np; ++k) {
    const Pair& pr = pairs[static_cast<std::size_t>(k)];
    const double* f = &pairForce_[static_cast<std::size_t>(9 * k)];
    const std::size_t i = pr.i, j = pr.j;
    p_.fx[j] += f[0]; p_.fy[j] += f[1]; p_.fz[j] += f[2];
    p_.fx[i] -= f[0]; p_.fy[i] -= f[1]; p_.fz[i] -= f[2];
    p_.tx[i] += f[3]; p_.ty[i] += f[4]; p_.tz[i] += f[5];
    p_.tx[j] += f[6]; p_.ty[j] += f[7]; p_.tz[j] += f[8];
  }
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
      const double fn = law.kn * delta - law.normalDamping(p_.mass[i]) * vn;
      const Vec vt = vc - vn * nrm;
      const Vec ft = tangential(wallXi_[i], nrm, vt, fn, law, dt);
      p_.fx[i] += ft.x; p_.fy[i] += ft.y; p_.fz[i] += fn + ft.z;
      const Vec t = cross((-p_.radius[i]) * nrm, ft);
      p_.tx[i] += t.x; p_.ty[i] += t.y; p_.tz[i] += t.z;
    }
  }
}

void DemEngine::step() {
  const double dt = settings_.dt, h = 0.5 * dt;
  const std::size_t n = p_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double im = p_.invMass[i], ii = p_.invInertia[i];
    p_.vx[i] += h * p_.fx[i] * im; p_.vy[i] += h * p_.fy[i] * im; p_.vz[i] += h * p_.fz[i] * im;
    p_.wx[i] += h * p_.tx[i] * ii; p_.wy[i] += h * p_.ty[i] * ii; p_.wz[i] += h * p_.tz[i] * ii;
    p_.x[i] += dt * p_.vx[i]; p_.y[i] += dt * p_.vy[i]; p_.z[i] += dt * p_.vz[i];
  }
  const Box& box = settings_.box;
  // Keep positions inside the periodic box. A particle moves far less than L in one step, so
  // one conditional shift suffices (std::floor is a library call on baseline x86-64).
  auto into = [](std::vector<double>& c, double L) {
    if (L <= 0.0) return;
    for (double& v : c) {
      if (v >= L) v -= L;
      else if (v < 0.0) v += L;
    }
  };
  into(p_.x, box.Lx);
  into(p_.y, box.Ly);
  into(p_.z, box.Lz);
  list_.update(p_);
  computeForces();
  for (std::size_t i = 0; i < n; ++i) {
    const double im = p_.invMass[i], ii = p_.invInertia[i];
    p_.vx[i] += h * p_.fx[i] * im; p_.vy[i] += h * p_.fy[i] * im; p_.vz[i] += h * p_.fz[i] * im;
    p_.wx[i] += h * p_.tx[i] * ii; p_.wy[i] += h * p_.ty[i] * ii; p_.wz[i] += h * p_.tz[i] * ii;
  }
  time_ += dt;
  ++steps_;
  check();
}

void DemEngine::check() const {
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
