// Cohesion slot `sjkr2`, the paper's Eq. 7: F = −k A with A = 2π δ (2R*) (LIGGGHTS cohesion_model_sjkr2.h),
// only while in contact.   pair: A = 4π R* δ     wall: A = 2π R_i δ
// Against Hertz a pair rests where (4/3)Y*√R* δ^1.5 = 4πkR*δ, i.e. δ = 9π²k²R*/Y*².
#pragma once

#include <numbers>

namespace cohesim {

struct CohesionSjkr2 {
  static constexpr const char* name = "sjkr2";
  static double pair_area(double /*r*/, double /*ri*/, double /*rj*/, double delta, double r_eff) {
    return 4.0 * std::numbers::pi * r_eff * delta;
  }
  static double wall_area(double ri, double /*dist*/, double delta) { return 2.0 * std::numbers::pi * ri * delta; }
};

struct CohesionNone {
  static constexpr const char* name = "none";
  static double pair_area(double, double, double, double, double) { return 0.0; }
  static double wall_area(double, double, double) { return 0.0; }
};

}  // namespace cohesim
