// Cohesion slot `sjkr`: F = −k A with A the area of the lens where the spheres intersect
// (LIGGGHTS cohesion_model_sjkr.h), only while in contact.
//   pair: A = −(π/4)(r−R_i−R_j)(r+R_i−R_j)(r−R_i+R_j)(r+R_i+R_j)/r²  (equal spheres: π(Rδ − δ²/4))
//   wall: A = π(R_i² − r²), r = distance of the centre from the wall
#pragma once

#include <numbers>

namespace cohesim {

struct CohesionSjkr {
  static constexpr const char* name = "sjkr";
  static double pair_area(double r, double ri, double rj, double /*delta*/, double /*r_eff*/) {
    return -0.25 * std::numbers::pi * ((r - ri - rj) * (r + ri - rj) * (r - ri + rj) * (r + ri + rj)) / (r * r);
  }
  static double wall_area(double ri, double dist, double /*delta*/) {
    return std::numbers::pi * (ri * ri - dist * dist);
  }
};

}  // namespace cohesim
