// Contact material constants as LIGGGHTS derives them (src/properties, MODEL_PARAMS::createYeff & co.).
// One material for all particles and walls (the paper gives one particle species); the formulas keep the
// two-body form so a second material only changes the arguments.
#pragma once

#include <cmath>
#include <numbers>

namespace cohesim {

// Y* = 1 / [(1 − ν_i²)/Y_i + (1 − ν_j²)/Y_j]
inline double effective_youngs(double y_i, double nu_i, double y_j, double nu_j) {
  return 1.0 / ((1.0 - nu_i * nu_i) / y_i + (1.0 - nu_j * nu_j) / y_j);
}

// G* = 1 / [2(2 − ν_i)(1 + ν_i)/Y_i + 2(2 − ν_j)(1 + ν_j)/Y_j]
inline double effective_shear(double y_i, double nu_i, double y_j, double nu_j) {
  return 1.0 / (2.0 * (2.0 - nu_i) * (1.0 + nu_i) / y_i + 2.0 * (2.0 - nu_j) * (1.0 + nu_j) / y_j);
}

// β = ln e / √(ln²e + π²); β ≤ 0, and β = 0 at e = 1 (no damping).
inline double damping_beta(double restitution) {
  const double l = std::log(restitution);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

// Rayleigh time t_R = π R √(ρ/G) / (0.1631 ν + 0.8766), G = Y / (2(1 + ν)), as LIGGGHTS's
// fix check/timestep/gran computes it; DEM users keep dt ≤ 20% of it.
inline double rayleigh_time(double radius, double density, double youngs, double poisson) {
  const double shear_modulus = youngs / (2.0 * (1.0 + poisson));
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus) / (0.1631 * poisson + 0.8766);
}
constexpr double kMaxRayleighFraction = 0.2;

// Elastic Hertz contact duration of a head-on impact at relative speed v:
// t_c = 2.87 (m*² / (R* Y*² v))^(1/5)  (Johnson, Contact Mechanics, §11.4).
inline double hertz_contact_time(double m_eff, double r_eff, double y_eff, double v) {
  return 2.87 * std::pow(m_eff * m_eff / (r_eff * y_eff * y_eff * v), 0.2);
}

}  // namespace cohesim
