// Di Felice (1994) drag as CFDEMcoupling implements it (DiFeliceDrag::setForce, model A):
//   Re = d ε |u_r| / ν,   C_d = (0.63 + 4.8/√Re)²,   χ = 3.7 − 0.65 exp(−(1.5 − log₁₀ Re)²/2)
//   F = (1/8) C_d ρ π d² ε^(2−χ) |u_r| u_r,   u_r = u_f − u_p
// As |u_r| → 0, β = F/|u_r| tends to 2.88 π ρ ν d ε^(1−χ): the Stokes-like limit, finite.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/fluid_force.hpp"

namespace cohesim {
namespace {

class DiFeliceDrag final : public DragModel {
 public:
  std::string name() const override { return "difelice"; }
  double coefficient(const ParticleState& p, const ParticleFlow& f, const LiquidProperties& l) const override {
    const double d = 2.0 * p.radius, eps = f.void_fraction, nu = l.viscosity / l.density;
    const double ur = norm(f.velocity - p.velocity);
    const double re = std::max(d * eps * ur / nu, 1e-12);
    const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
    const double lg = 1.5 - std::log10(re);
    const double chi = 3.7 - 0.65 * std::exp(-0.5 * lg * lg);
    // C_d |u_r| written as C_d Re ν/(dε) so that u_r = 0 stays finite.
    return 0.125 * cd * re * nu / (d * eps) * l.density * std::numbers::pi * d * d * std::pow(eps, 2.0 - chi);
  }
};

}  // namespace

DragModelInfo difelice_drag_info() {
  return {"difelice", "Di Felice (1994) drag with the voidage function eps^(2 - chi), as CFDEMcoupling",
          [] { return std::make_unique<DiFeliceDrag>(); }};
}

}  // namespace cohesim
