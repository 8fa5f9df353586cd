// Tangential slot: linear spring with history and a Coulomb cap, LIGGGHTS `tangential history`
// (tangential_model_history.h).
//   ξ += v_t dt, then projected onto the tangent plane (the contact rotates);  F_t = −k_t ξ
//   if k_t|ξ| > μ|F_n|: F_t scaled to μ|F_n| and ξ = −F_t/k_t (sliding: no damping)
//   else F_t −= γ_t v_t
// F_n here is the normal force without cohesion (LIGGGHTS 3.8, `tangential_reduce off`).
// Written without branches (both outcomes computed, one selected) so batches of contacts vectorise.
#pragma once

#include <cmath>

#include "engine/vec3.hpp"

namespace cohesim {

template <bool UpdateHistory>
inline Vec3 tangential_history(Vec3& shear, const Vec3& vt, const Vec3& n, double kt, double gamma_t, double fn,
                               double friction, double dt) {
  if constexpr (UpdateHistory) {
    shear += vt * dt;
    shear -= n * dot(shear, n);
  }
  const Vec3 spring = shear * -kt;
  const double ft_max = friction * std::fabs(fn);
  const double ft_shear2 = kt * kt * dot(shear, shear);  // compared squared: k_t|ξ| > μ|F_n|
  const bool sliding = ft_shear2 > ft_max * ft_max;
  const double scale = ft_max / std::sqrt(ft_shear2);  // used only when sliding (then ft_shear2 > 0)
  const Vec3 damped = spring - vt * gamma_t;
  const Vec3 ft{sliding ? spring.x * scale : damped.x, sliding ? spring.y * scale : damped.y,
                sliding ? spring.z * scale : damped.z};
  const double back = -1.0 / kt;
  shear = {sliding ? ft.x * back : shear.x, sliding ? ft.y * back : shear.y, sliding ? ft.z * back : shear.z};
  return ft;
}

}  // namespace cohesim
