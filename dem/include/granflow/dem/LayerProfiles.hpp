#pragma once
// Time-averaged profiles across the flowing layer in horizontal layers of thickness dz
// (docs/physics.md §2 observables), accumulated from snapshots of a DemEngine:
//   u(z), omega_y(z)         mass-weighted mean velocity along x, mean spin about y;
//   phi(z)                   volume fraction (exact sphere-slab intersections);
//   T(z)                     granular temperature <|v - u_layer|^2> / 3 (mass-weighted);
//   sigma(z)                 stress, compressive positive: kinetic sum m v'_a v'_b / V plus
//                            contact virial sum over contacts of l_a f_b / V (l from i to j,
//                            f the force on j), spread over the layers the branch segment
//                            crosses in proportion to its height in each;
//   gamma_dot = du/dz        central differences;
//   mu = |sigma_xz| / sigma_zz and I = gamma_dot d / sqrt(sigma_zz / rho_p), rho_p = 6/pi
//                            (the GDR MiDi convention with sigma_zz as the pressure).
// In a steady uniform chute flow the momentum balance gives sigma_xz / sigma_zz = tan theta
// and sigma_zz(z) = the weight of the material above per unit area times cos theta.
// The summaries (k_omega, mean mu) exclude layers within `exclude` of the base (z = 0) and of
// the free surface h; they are NaN when no layer is left (a layer thinner than 2 exclude + dz).
#include <array>
#include <cstddef>
#include <vector>

#include "granflow/dem/DemEngine.hpp"

namespace granflow::dem {

struct LayerProfile {
  std::vector<double> z;  ///< layer centres, d
  std::vector<double> u, omegaY, phi, temperature;
  std::vector<double> sxx, syy, szz, sxz;           ///< total stress, m g / d^2
  std::vector<double> szzKinetic, sxzKinetic;       ///< kinetic parts alone
  std::vector<double> gammaDot, mu, inertialNumber;
  std::vector<int> included;                         ///< 1 when outside the excluded zones
  /// Standard errors of u, phi, omega_y and mu per layer (block averages of the snapshot
  /// series); NaN when unknown (fewer than two samples, or sums restored from a checkpoint
  /// written before the series was kept).
  std::vector<double> uErr, phiErr, omegaYErr, muErr;
  double kOmega = 0.0, kOmegaErr = 0.0;              ///< omega_y = k_omega gamma_dot (fit through 0)
  double muBulk = 0.0;                               ///< mean of mu over the included layers
  int samples = 0;
};

class LayerProfiles {
 public:
  /// Layers [k dz, (k+1) dz) for k = 0 .. ceil(zTop/dz) - 1 over the periodic area Lx * Ly;
  /// particles [0, baseCount) are the fixed base and are not counted.
  LayerProfiles(double dz, double zTop, double Lx, double Ly, std::size_t baseCount);
  /// Accumulates one snapshot; the engine must have recorded contact forces for its current
  /// positions (DemEngine::setRecordContactForces, then at least one step).
  void sample(const DemEngine& engine);
  /// The time average over the samples so far, with the summaries for a surface at h.
  LayerProfile result(double h, double exclude) const;
  int samples() const { return samples_; }
  /// Everything accumulated so far as one flat array (for checkpoints: the sample count, the
  /// per-layer sums, then the per-sample layer series), and its restoration into a
  /// LayerProfiles built with the same layers; throws DemError on a size mismatch.
  std::vector<double> sums() const;
  void restoreSums(const std::vector<double>& sums);

 private:
  std::size_t layerOf(double z) const;  // layers_ when outside
  // Every per-layer sum, for the constructor and the checkpoint pair (const or not).
  template <class Self>
  static auto accumulatorsOf(Self& s) {
    return std::array{&s.mass_, &s.mu_, &s.mv_, &s.spin_, &s.count_, &s.volume_, &s.temperature_, &s.temperatureSamples_,
                      &s.kxx_, &s.kyy_, &s.kzz_, &s.kxz_, &s.cxx_, &s.cyy_, &s.czz_, &s.cxz_};
  }
  double dz_, area_;
  std::size_t layers_, base_;
  int samples_ = 0;
  // Per layer, summed over samples.
  std::vector<double> mass_, mu_, mv_, spin_, count_, volume_, temperature_, temperatureSamples_;
  std::vector<double> kxx_, kyy_, kzz_, kxz_, cxx_, cyy_, czz_, cxz_;
  // Per sample and layer: u, phi, omega_y and sxz/szz of that snapshot (NaN where empty).
  static constexpr std::size_t kSeriesFields = 4;
  std::vector<double> series_;
  bool seriesComplete_ = true;
};

}  // namespace granflow::dem
