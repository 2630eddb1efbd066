#include "granflow/dem/LayerProfiles.hpp"

#include "granflow/dem/BlockAverage.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace granflow::dem {
namespace {

// Volume of the sphere (centre zc, radius r) between the planes z = a and z = b.
double slabVolume(double zc, double r, double a, double b) {
  const double lo = std::max(a, zc - r) - zc, hi = std::min(b, zc + r) - zc;
  if (hi <= lo) return 0.0;
  return std::numbers::pi * (r * r * (hi - lo) - (hi * hi * hi - lo * lo * lo) / 3.0);
}

}  // namespace

LayerProfiles::LayerProfiles(double dz, double zTop, double Lx, double Ly, std::size_t baseCount)
    : dz_(dz), area_(Lx * Ly), layers_(static_cast<std::size_t>(std::max(1.0, std::ceil(zTop / dz)))), base_(baseCount) {
  if (!(dz > 0.0 && zTop > 0.0 && Lx > 0.0 && Ly > 0.0)) throw std::invalid_argument("layer profiles: need dz, zTop, Lx, Ly > 0");
  for (auto* v : accumulatorsOf(*this)) v->assign(layers_, 0.0);
}

std::vector<double> LayerProfiles::sums() const {
  std::vector<double> out{static_cast<double>(samples_)};
  for (const auto* v : accumulatorsOf(*this)) out.insert(out.end(), v->begin(), v->end());
  out.insert(out.end(), series_.begin(), series_.end());
  return out;
}

void LayerProfiles::restoreSums(const std::vector<double>& sums) {
  auto acc = accumulatorsOf(*this);
  const std::size_t fixed = 1 + acc.size() * layers_;
  const std::size_t saved = sums.empty() ? 0 : static_cast<std::size_t>(sums[0]);
  const std::size_t withSeries = fixed + kSeriesFields * layers_ * saved;
  // Sums saved before the per-sample series existed restore without it: the profiles are
  // complete, their error bars unknown.
  if (sums.size() != fixed && sums.size() != withSeries)
    throw DemError("layer profiles: " + std::to_string(sums.size()) + " saved sums for " + std::to_string(layers_) +
                   " layers (expected " + std::to_string(withSeries) + ")");
  samples_ = static_cast<int>(sums[0]);
  auto from = sums.begin() + 1;
  for (auto* v : acc) {
    std::copy(from, from + static_cast<long>(layers_), v->begin());
    from += static_cast<long>(layers_);
  }
  series_.assign(from, sums.end());
  seriesComplete_ = sums.size() == withSeries;
}

std::size_t LayerProfiles::layerOf(double z) const {
  if (z < 0.0) return layers_;
  const auto k = static_cast<std::size_t>(z / dz_);
  return k < layers_ ? k : layers_;
}

void LayerProfiles::sample(const DemEngine& engine) {
  if (!engine.contactForcesReady())
    throw std::logic_error("layer profiles: the engine has not recorded contact forces (setRecordContactForces, then step)");
  const Particles& p = engine.particles();
  const std::size_t L = layers_;
  std::vector<double> m(L, 0.0), mvx(L, 0.0), mvy(L, 0.0), mvz(L, 0.0), mxx(L, 0.0), myy(L, 0.0), mzz(L, 0.0), mxz(L, 0.0);
  std::vector<double> snapshotVolume(L, 0.0), snapshotSpin(L, 0.0), snapshotCount(L, 0.0);
  for (std::size_t i = base_; i < p.size(); ++i) {
    for (std::size_t k = 0; k < L; ++k)
      snapshotVolume[k] += slabVolume(p.z[i], p.radius[i], dz_ * static_cast<double>(k), dz_ * static_cast<double>(k + 1));
    const std::size_t k = layerOf(p.z[i]);
    if (k == L) continue;
    const double mi = p.mass[i];
    m[k] += mi;
    mvx[k] += mi * p.vx[i]; mvy[k] += mi * p.vy[i]; mvz[k] += mi * p.vz[i];
    mxx[k] += mi * p.vx[i] * p.vx[i]; myy[k] += mi * p.vy[i] * p.vy[i]; mzz[k] += mi * p.vz[i] * p.vz[i];
    mxz[k] += mi * p.vx[i] * p.vz[i];
    snapshotSpin[k] += p.wy[i];
    snapshotCount[k] += 1.0;
  }
  for (std::size_t k = 0; k < L; ++k) {
    volume_[k] += snapshotVolume[k];
    spin_[k] += snapshotSpin[k];
    count_[k] += snapshotCount[k];
  }
  std::vector<double> sxz(L, 0.0), szz(L, 0.0);  // this snapshot's virial sums, for the series
  for (std::size_t k = 0; k < L; ++k) {
    if (m[k] <= 0.0) continue;
    // Fluctuations about this snapshot's layer mean: sum m v'_a v'_b = sum m v_a v_b - M V_a V_b.
    const double kx = mxx[k] - mvx[k] * mvx[k] / m[k], ky = myy[k] - mvy[k] * mvy[k] / m[k], kz = mzz[k] - mvz[k] * mvz[k] / m[k];
    const double kxz = mxz[k] - mvx[k] * mvz[k] / m[k];
    kxx_[k] += kx; kyy_[k] += ky; kzz_[k] += kz;
    kxz_[k] += kxz;
    szz[k] = kz;
    sxz[k] = kxz;
    temperature_[k] += (kx + ky + kz) / (3.0 * m[k]);
    temperatureSamples_[k] += 1.0;
    mass_[k] += m[k];
    mu_[k] += mvx[k];
    mv_[k] += mvz[k];
  }
  // Contact virial l (i -> j, minimum image) times the force on j, spread along the branch
  // segment: each layer gets the fraction of the segment's height inside it (a contact lying
  // flat goes to its midpoint's layer). Assigning half to each sphere's layer instead leaves
  // the layering of the packing in the profile (~10 % layer-to-layer scatter at rest).
  const Box& box = engine.box();
  const auto& pairs = engine.neighbors().pairs();
  const auto& force = engine.contactForces();
  const double zTop = dz_ * static_cast<double>(L);
  for (std::size_t c = 0; c < pairs.size(); ++c) {
    const Pair& pr = pairs[c];
    if (!pr.touching) continue;
    const double* f = &force[DemEngine::kContactSlot * c];
    const double lx = Box::wrap(p.x[pr.j] - p.x[pr.i], box.Lx), ly = Box::wrap(p.y[pr.j] - p.y[pr.i], box.Ly),
                 lz = Box::wrap(p.z[pr.j] - p.z[pr.i], box.Lz);
    const double vxx = lx * f[0], vyy = ly * f[1], vzz = lz * f[2], vxz = 0.5 * (lx * f[2] + lz * f[0]);
    auto add = [&](std::size_t k, double w) {
      cxx_[k] += w * vxx; cyy_[k] += w * vyy; czz_[k] += w * vzz; cxz_[k] += w * vxz;
      szz[k] += w * vzz; sxz[k] += w * vxz;
    };
    const double za = std::min(p.z[pr.i], p.z[pr.i] + lz), zb = std::max(p.z[pr.i], p.z[pr.i] + lz);
    if (zb - za < 1e-9 * dz_) {
      const std::size_t k = layerOf(za);
      if (k < L) add(k, 1.0);
      continue;
    }
    const double lo = std::max(za, 0.0), hi = std::min(zb, zTop);
    for (std::size_t k = layerOf(lo); k < L && dz_ * static_cast<double>(k) < hi; ++k) {
      const double a = std::max(lo, dz_ * static_cast<double>(k)), b = std::min(hi, dz_ * static_cast<double>(k + 1));
      if (b > a) add(k, (b - a) / (zb - za));
    }
  }
  // This snapshot's layer values (NaN where a layer is empty), for the error bars; not after a
  // restore without them (the series would miss the samples before it).
  const double nan = std::numeric_limits<double>::quiet_NaN(), V = area_ * dz_;
  for (std::size_t k = 0; k < L && seriesComplete_; ++k) {
    series_.push_back(m[k] > 0.0 ? mvx[k] / m[k] : nan);
    series_.push_back(snapshotVolume[k] / V);
    series_.push_back(snapshotCount[k] > 0.0 ? snapshotSpin[k] / snapshotCount[k] : nan);
    series_.push_back(szz[k] > 0.0 ? sxz[k] / szz[k] : nan);
  }
  ++samples_;
}

LayerProfile LayerProfiles::result(double h, double exclude) const {
  LayerProfile r;
  r.samples = samples_;
  if (samples_ == 0) return r;
  const double ns = static_cast<double>(samples_), V = area_ * dz_;
  const double rhoP = 6.0 / std::numbers::pi;  // a sphere of diameter 1 has mass 1
  std::size_t top = 0;
  for (std::size_t k = 0; k < layers_; ++k)
    if (count_[k] > 0.0) top = k + 1;
  for (std::size_t k = 0; k < top; ++k) {
    const double zc = (static_cast<double>(k) + 0.5) * dz_;
    r.z.push_back(zc);
    r.u.push_back(mass_[k] > 0.0 ? mu_[k] / mass_[k] : 0.0);
    r.omegaY.push_back(count_[k] > 0.0 ? spin_[k] / count_[k] : 0.0);
    r.phi.push_back(volume_[k] / (ns * V));
    r.temperature.push_back(temperatureSamples_[k] > 0.0 ? temperature_[k] / temperatureSamples_[k] : 0.0);
    r.szzKinetic.push_back(kzz_[k] / (ns * V));
    r.sxzKinetic.push_back(kxz_[k] / (ns * V));
    r.sxx.push_back((kxx_[k] + cxx_[k]) / (ns * V));
    r.syy.push_back((kyy_[k] + cyy_[k]) / (ns * V));
    r.szz.push_back((kzz_[k] + czz_[k]) / (ns * V));
    r.sxz.push_back((kxz_[k] + cxz_[k]) / (ns * V));
    r.included.push_back(zc - 0.5 * dz_ >= exclude && zc + 0.5 * dz_ <= h - exclude ? 1 : 0);
  }
  const std::size_t n = r.z.size();
  // Error bars: the standard error of each layer's snapshot series by block averaging (the
  // snapshots are correlated in time). mu's is that of the snapshots' sxz/szz, the error of the
  // ratio of the time sums to first order.
  for (auto* e : {&r.uErr, &r.phiErr, &r.omegaYErr, &r.muErr}) e->assign(n, std::numeric_limits<double>::quiet_NaN());
  if (seriesComplete_ && samples_ >= 2) {
    std::array<std::vector<double>*, kSeriesFields> errs{&r.uErr, &r.phiErr, &r.omegaYErr, &r.muErr};
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t f = 0; f < kSeriesFields; ++f) {
        std::vector<double> v;
        for (std::size_t s = 0; s < static_cast<std::size_t>(samples_); ++s) {
          const double x = series_[(s * layers_ + k) * kSeriesFields + f];
          if (!std::isnan(x)) v.push_back(x);
        }
        if (v.size() >= 2) (*errs[f])[k] = blockAverage(v).stdError;
      }
  }
  r.gammaDot.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 < n ? k + 1 : k;
    if (b > a) r.gammaDot[k] = (r.u[b] - r.u[a]) / (r.z[b] - r.z[a]);
  }
  double sgw = 0.0, sgg = 0.0, muSum = 0.0;
  int used = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double szz = r.szz[k];
    r.mu.push_back(szz > 0.0 ? std::fabs(r.sxz[k]) / szz : 0.0);
    r.inertialNumber.push_back(szz > 0.0 ? std::fabs(r.gammaDot[k]) / std::sqrt(szz / rhoP) : 0.0);
    if (!r.included[k]) continue;
    sgw += r.gammaDot[k] * r.omegaY[k];
    sgg += r.gammaDot[k] * r.gammaDot[k];
    muSum += r.mu.back();
    ++used;
  }
  // Nothing to summarise when no layer is outside the excluded zones (a thin layer).
  r.muBulk = used > 0 ? muSum / used : std::numeric_limits<double>::quiet_NaN();
  r.kOmega = r.kOmegaErr = std::numeric_limits<double>::quiet_NaN();
  if (sgg > 0.0) {
    r.kOmega = sgw / sgg;
    double ss = 0.0;
    for (std::size_t k = 0; k < n; ++k)
      if (r.included[k]) ss += std::pow(r.omegaY[k] - r.kOmega * r.gammaDot[k], 2);
    r.kOmegaErr = used > 1 ? std::sqrt(ss / (used - 1) / sgg) : std::numeric_limits<double>::quiet_NaN();
  }
  return r;
}

}  // namespace granflow::dem
