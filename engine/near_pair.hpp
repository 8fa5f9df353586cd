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
#include <cmath>
#include <numbers>

#include "engine/contact_batch.hpp"
#include "engine/contact_law.hpp"
#include "engine/vec3.hpp"

namespace cohesim {

// Written without branches (each term computed, then kept or not: f − 0 = f), so batches of pairs vectorise.
inline double near_pair_force(const ContactLaw& law, double gap, double vn, double r_eff) {
  const double film =
      6.0 * std::numbers::pi * law.lubrication_viscosity * r_eff * r_eff * vn / std::max(gap, law.lubrication_min_gap);
  const double range = 2.0 * std::numbers::pi * law.cohesion_k * r_eff * (law.cohesion_range - std::max(gap, 0.0));
  double f = 0.0;
  f -= law.lubrication_cutoff > 0.0 && gap < law.lubrication_cutoff ? film : 0.0;
  f -= law.cohesion_range > 0.0 && gap < law.cohesion_range ? range : 0.0;
  return f;
}

// The near-pair forces of a batch's near pairs (ContactBatch::near_*), along n.
inline void resolve_near_pairs(const ContactLaw& law, ContactBatch& b, size_t n) {
  const double* __restrict dx = b.near_dx, * __restrict dy = b.near_dy, * __restrict dz = b.near_dz;
  const double* __restrict dvx = b.near_dvx, * __restrict dvy = b.near_dvy, * __restrict dvz = b.near_dvz;
  const double* __restrict ri = b.near_ri, * __restrict rj = b.near_rj;
  double* __restrict fx = b.near_fx, * __restrict fy = b.near_fy, * __restrict fz = b.near_fz;
#pragma GCC ivdep
  for (size_t c = 0; c < n; ++c) {
    const Vec3 d{dx[c], dy[c], dz[c]};
    const double r = std::sqrt(dot(d, d));
    const Vec3 en = d * (1.0 / r);
    const double r_eff = ri[c] * rj[c] / (ri[c] + rj[c]);
    const Vec3 f = en * near_pair_force(law, r - ri[c] - rj[c], dot(Vec3{dvx[c], dvy[c], dvz[c]}, en), r_eff);
    fx[c] = f.x, fy[c] = f.y, fz[c] = f.z;
  }
}

}  // namespace cohesim
