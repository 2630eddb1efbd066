#pragma once
// Linear spring-dashpot contact with a Cundall-Strack tangential spring (docs/physics.md §2),
// in units of the particle mass m, diameter d and gravity g:
//   F_n = k_n delta n - c_n v_n,   c_n = 2 zeta sqrt(m_eff k_n),
//   zeta = -ln e / sqrt(pi^2 + ln^2 e)         (restitution form, the default), or
//   c_n = m_eff gamma_n                         (LAMMPS gran/hooke/history form),
//   F_t = -k_t xi - c_t v_t,  |F_t| <= mu |F_n|  (xi rescaled on sliding).
// The normal force is not clamped at zero (as in LAMMPS), so e is exact for a binary impact.
#include <cmath>
#include <numbers>

namespace granflow::dem {

enum class DampingForm { Restitution, FixedGamma };

struct ContactLaw {
  double kn = 7.5e5;   ///< m g / d
  double kt = 7.5e5;   ///< m g / d
  double restitution = 0.56;
  double gammaN = 0.0;  ///< 1/tau, FixedGamma form only
  double ct = 0.0;      ///< tangential damping, m / tau
  double mu = 0.5;
  DampingForm damping = DampingForm::Restitution;

  double zeta() const {
    const double l = std::log(restitution);
    return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
  }
  /// Normal damping coefficient for a pair of effective mass mEff.
  double normalDamping(double mEff) const {
    return damping == DampingForm::Restitution ? 2.0 * zeta() * std::sqrt(mEff * kn) : mEff * gammaN;
  }
  /// Contact duration of a pair of effective mass mEff (damped oscillator half period).
  double contactTime(double mEff) const {
    const double w0 = std::sqrt(kn / mEff);
    const double z = damping == DampingForm::Restitution ? zeta() : 0.5 * gammaN / w0;
    return std::numbers::pi / (w0 * std::sqrt(std::max(1e-300, 1.0 - z * z)));
  }
};

}  // namespace granflow::dem
