// Normal slot: Hertz with restitution damping, LIGGGHTS `model hertz` (normal_model_hertz.h).
//   S_n = 2Y*√(R*δ), k_n = (4/3)Y*√(R*δ), k_t = S_t = 8G*√(R*δ)
//   γ_n = −2√(5/6) β √(S_n m*),  γ_t = −2√(5/6) β √(S_t m*)
//   F_n = k_n δ − γ_n v_n   (along n, positive repels; v_n < 0 approaching). No force limiter
//   (LIGGGHTS's limitForce is off by default), so the damping can pull while the pair separates.
#pragma once

#include <cmath>

#include "engine/contact_law.hpp"

namespace cohesim {

struct HertzResult {
  double fn;       // N, normal force without cohesion: the Coulomb and rolling caps use this one
  double kt;       // N/m, tangential stiffness
  double gamma_t;  // N·s/m, tangential damping
};

inline HertzResult hertz_normal(const ContactLaw& law, double delta, double r_eff, double m_eff, double vn) {
  const double sqrt_rd = std::sqrt(r_eff * delta);
  const double sn = 2.0 * law.y_eff * sqrt_rd;
  const double kn = (4.0 / 3.0) * law.y_eff * sqrt_rd;
  const double gamma_n = law.gamma_factor() * std::sqrt(sn * m_eff);
  return {kn * delta - gamma_n * vn, 8.0 * law.g_eff * sqrt_rd, gamma_n * law.tangential_gamma_ratio()};
}

}  // namespace cohesim
