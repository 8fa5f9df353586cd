// Tangential slot: linear spring with history and a Coulomb cap, LIGGGHTS `tangential history`
// (tangential_model_history.h).
//   ξ += v_t dt, then projected onto the tangent plane (the contact rotates);  F_t = −k_t ξ
//   if k_t|ξ| > μ|F_n|: F_t scaled to μ|F_n| and ξ = −F_t/k_t (sliding: no damping)
//   else F_t −= γ_t v_t
// F_n here is the normal force without cohesion (LIGGGHTS 3.8, `tangential_reduce off`).
#pragma once

#include <cmath>

#include "engine/vec3.hpp"

namespace cohesim {

inline Vec3 tangential_history(Vec3& shear, const Vec3& vt, const Vec3& n, double kt, double gamma_t, double fn,
                               double friction, double dt, bool update_history) {
  if (update_history) {
    shear += vt * dt;
    shear -= n * dot(shear, n);
  }
  const double shear_len = norm(shear);
  Vec3 ft = shear * -kt;
  const double ft_shear = kt * shear_len;
  const double ft_max = friction * std::fabs(fn);
  if (ft_shear > ft_max) {
    if (shear_len != 0.0) {
      ft *= ft_max / ft_shear;
      shear = ft * (-1.0 / kt);
    } else {
      ft = {};
    }
  } else {
    ft -= vt * gamma_t;
  }
  return ft;
}

}  // namespace cohesim
