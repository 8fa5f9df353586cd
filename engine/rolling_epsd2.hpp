// Rolling slot: elastic-plastic spring, LIGGGHTS `rolling_friction epsd2` (rolling_model_epsd2.h).
//   ω_t = ω_rel − (ω_rel·n) n (torsion removed);  k_r = k_t R*²
//   M_r = M_r,old + k_r ω_t dt, capped at |F_n| R* μ_r;  no dashpot (that is plain epsd)
// The torque is subtracted from i and added to j. F_n is the normal force without cohesion.
#pragma once

#include <cmath>

#include "engine/vec3.hpp"

namespace cohesim {

template <bool UpdateHistory>
inline Vec3 rolling_epsd2(Vec3& history, const Vec3& w_rel, const Vec3& n, double kt, double r_eff, double fn,
                          double rolling_friction, double dt) {
  Vec3 torque = history;
  if constexpr (UpdateHistory) torque += (w_rel - n * dot(w_rel, n)) * (kt * r_eff * r_eff * dt);
  const double mag2 = dot(torque, torque);
  const double cap = std::fabs(fn) * r_eff * rolling_friction;
  const double scale = mag2 > cap * cap ? cap / std::sqrt(mag2) : 1.0;
  history = torque * scale;
  return history;
}

}  // namespace cohesim
