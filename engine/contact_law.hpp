// The constants of one contact law, derived once from the case (material.hpp has the formulas).
#pragma once

#include <cmath>

#include "engine/material.hpp"

namespace cohesim {

enum class CohesionModel { none, sjkr, sjkr2 };

struct ContactLaw {
  double y_eff = 0.0;             // Pa, Y*
  double g_eff = 0.0;             // Pa, G*
  double beta = 0.0;              // damping β from the restitution
  double friction = 0.0;          // μ
  double rolling_friction = 0.0;  // μ_r (EPSD2); 0: rolling resistance off
  CohesionModel cohesion = CohesionModel::none;
  double cohesion_k = 0.0;  // J/m³
  bool wall_cohesion = false;

  // Set by effects (engine/effect_*.cpp); all zero: off, the paper's law.
  double wall_friction = -1.0;  // μ against the walls; < 0: the particles' μ
  // Normal lubrication of near pairs, F = 6πμR*² v_n / max(h, h_min) for gaps h < h_cut (near_pair.hpp).
  double lubrication_viscosity = 0.0, lubrication_cutoff = 0.0, lubrication_min_gap = 0.0;  // Pa·s, m, m
  double cohesion_range = 0.0;  // m: cohesion F = 2πkR*(D − h) acts up to a gap D (near_pair.hpp)
  // Wet restitution (Legendre et al. 2006): e = e_dry exp(−St_c/St), St = m* v_impact / (6πμR*²).
  double wet_critical_stokes = 0.0, wet_dry_restitution = 1.0, wet_viscosity = 0.0;

  // γ_n = −2√(5/6) β √(S_n m*) with S_n = 2Y*√(R*δ); γ_t uses S_t = 8G*√(R*δ) = S_n · 4G*/Y*.
  double gamma_factor() const { return -2.0 * std::sqrt(5.0 / 6.0) * beta; }
  double tangential_gamma_ratio() const { return std::sqrt(4.0 * g_eff / y_eff); }
  bool rolling() const { return rolling_friction > 0.0; }
  bool near_forces() const { return lubrication_cutoff > 0.0 || cohesion_range > 0.0; }
  bool wet() const { return wet_critical_stokes > 0.0; }
  double wall_mu() const { return wall_friction >= 0.0 ? wall_friction : friction; }
  double near_reach() const { return lubrication_cutoff > cohesion_range ? lubrication_cutoff : cohesion_range; }

  // One material for particles and walls: Y* and G* of two identical bodies.
  static ContactLaw from_material(double youngs, double poisson, double restitution, double friction,
                                  double rolling_friction, CohesionModel cohesion, double k, bool wall_cohesion) {
    ContactLaw law;
    law.y_eff = effective_youngs(youngs, poisson, youngs, poisson);
    law.g_eff = effective_shear(youngs, poisson, youngs, poisson);
    law.beta = damping_beta(restitution);
    law.friction = friction;
    law.rolling_friction = rolling_friction;
    law.cohesion = cohesion;
    law.cohesion_k = k;
    law.wall_cohesion = wall_cohesion;
    return law;
  }
};

}  // namespace cohesim
