// Normal slot: Hertz with restitution damping, LIGGGHTS `model hertz` (normal_model_hertz.h).
//   S_n = 2Y*√(R*δ), k_n = (4/3)Y*√(R*δ), k_t = S_t = 8G*√(R*δ)
//   γ_n = −2√(5/6) β √(S_n m*),  γ_t = −2√(5/6) β √(S_t m*)
//   F_n = k_n δ − γ_n v_n   (along n, positive repels; v_n < 0 approaching). No force limiter
//   (LIGGGHTS's limitForce is off by default), so the damping can pull while the pair separates.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/contact_law.hpp"

namespace cohesim {

struct HertzResult {
  double fn;       // N, normal force without cohesion: the Coulomb and rolling caps use this one
  double kt;       // N/m, tangential stiffness
  double gamma_t;  // N·s/m, tangential damping
};

// `gamma_factor`: −2√(5/6)β of the contact (law.gamma_factor(), or that of a wet restitution).
inline HertzResult hertz_normal(const ContactLaw& law, double delta, double r_eff, double m_eff, double vn,
                                double gamma_factor) {
  const double sqrt_rd = std::sqrt(r_eff * delta);
  const double sn = 2.0 * law.y_eff * sqrt_rd;
  const double kn = (4.0 / 3.0) * law.y_eff * sqrt_rd;
  const double gamma_n = gamma_factor * std::sqrt(sn * m_eff);
  return {kn * delta - gamma_n * vn, 8.0 * law.g_eff * sqrt_rd, gamma_n * law.tangential_gamma_ratio()};
}
inline HertzResult hertz_normal(const ContactLaw& law, double delta, double r_eff, double m_eff, double vn) {
  return hertz_normal(law, delta, r_eff, m_eff, vn, law.gamma_factor());
}

// Wet restitution (Legendre et al. 2006, sphere–wall impacts in liquids; here with the pair's m* and R*):
// e = e_dry exp(−St_c/St), St = m* v_impact / (6πμR*²) (= ρ_p d v/(9μ) for a sphere on a wall), and the
// damping factor −2√(5/6)β(e), β = ln e / √(ln²e + π²), written with ln e directly so that e → 0 is finite.
inline double wet_gamma_factor(const ContactLaw& law, double v_impact, double r_eff, double m_eff) {
  const double stokes = m_eff * v_impact / (6.0 * std::numbers::pi * law.wet_viscosity * r_eff * r_eff);
  const double ln_e = std::log(law.wet_dry_restitution) - law.wet_critical_stokes / std::max(stokes, 1e-300);
  return -2.0 * std::sqrt(5.0 / 6.0) * ln_e / std::sqrt(ln_e * ln_e + std::numbers::pi * std::numbers::pi);
}

}  // namespace cohesim
