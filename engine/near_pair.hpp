// Forces between particles that are near but need not touch, set by effects (contact_law.hpp). Gap
// h = r − R_i − R_j (negative in contact); both act along n (from j to i), positive repels.
//
// Lubrication (effect_lubrication.cpp): the squeeze film between two spheres, Reynolds' lubrication limit
// for h ≪ R*: F = −6πμ R*² v_n / h (v_n = (v_i − v_j)·n < 0 approaching, so the film resists approach and
// separation alike; Kim & Karrila 1991, §9.3; R* = R_iR_j/(R_i + R_j)). The film is cut off beyond h_cut,
// where the liquid solver's drag takes over, and regularised at h_min (surface roughness), which is also the
// gap used while the pair is in contact.
//
// Cohesion range (effect_cohesion_range.cpp): SJKR's energy density k acting over the surfaces that are
// closer than a range D, as a liquid bridge or a swollen, hairy surface does. For spheres the local gap at a
// distance ρ from the axis is h + ρ²/(2R*) (paraboloid), so the area within D is π ρ² = 2πR*(D − h): F =
// −2πkR*(D − h) for 0 ≤ h < D, and −2πkR*D in contact (added to SJKR's own term, so the force is continuous
// at h = 0 and zero at h = D).
#pragma once

#include <algorithm>
#include <numbers>

#include "engine/contact_law.hpp"

namespace cohesim {

inline double near_pair_force(const ContactLaw& law, double gap, double vn, double r_eff) {
  double f = 0.0;
  if (law.lubrication_cutoff > 0.0 && gap < law.lubrication_cutoff)
    f -= 6.0 * std::numbers::pi * law.lubrication_viscosity * r_eff * r_eff * vn /
         std::max(gap, law.lubrication_min_gap);
  if (law.cohesion_range > 0.0 && gap < law.cohesion_range)
    f -= 2.0 * std::numbers::pi * law.cohesion_k * r_eff * (law.cohesion_range - std::max(gap, 0.0));
  return f;
}

}  // namespace cohesim
