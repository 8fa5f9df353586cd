// Saffman lift with Mei's correction: a sphere slipping through a shear flow is pushed across it
// (Saffman 1965, the Re → 0 limit; Mei 1992 for finite Re; as CFDEMcoupling's MeiLift):
//   F_L = 1.615 d² √(ρ_f μ) |ω|^(−1/2) f (u_r × ω),   u_r = u_f − v_p, ω = ∇×u_f,
//   Re_p = d|u_r|/ν, Re_ω = |ω|d²/ν, β = Re_ω/(2 Re_p),
//   f = (1 − 0.3314 √β) exp(−Re_p/10) + 0.3314 √β  (Re_p ≤ 40),   f = 0.0524 √(β Re_p)  (Re_p > 40).
// A particle lagging the flow (u_r along the flow) moves towards the faster side. Strength: a multiplier of F_L.
#include <cmath>

#include "engine/case.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/fluid_force.hpp"

namespace cohesim {
namespace {

class MeiLift final : public FluidForce {
 public:
  explicit MeiLift(double multiplier) : multiplier_(multiplier) {}
  std::string name() const override { return "lift"; }
  bool needs_vorticity() const override { return true; }
  Vec3 force(const ParticleState& p, const ParticleFlow& f, const LiquidProperties& l) override {
    const Vec3 ur = f.velocity - p.velocity;
    const double w = norm(f.vorticity), slip = norm(ur);
    if (w <= 0.0 || slip <= 0.0) return {};
    const double d = 2.0 * p.radius, nu = l.viscosity / l.density;
    const double re_p = d * slip / nu, re_w = w * d * d / nu, beta = 0.5 * re_w / re_p;
    const double correction = re_p <= 40.0
                                  ? (1.0 - 0.3314 * std::sqrt(beta)) * std::exp(-0.1 * re_p) + 0.3314 * std::sqrt(beta)
                                  : 0.0524 * std::sqrt(beta * re_p);
    return cross(ur, f.vorticity) * (multiplier_ * 1.615 * d * d * std::sqrt(l.density * l.viscosity / w) * correction);
  }

 private:
  double multiplier_;
};

}  // namespace

std::unique_ptr<FluidForce> make_mei_lift(double multiplier) { return std::make_unique<MeiLift>(multiplier); }

EffectInfo lift_effect() {
  EffectInfo e{"lift", "Saffman shear lift with Mei's finite-Re correction, 1.615 d^2 sqrt(rho mu/|w|) f (u_r x w)", "",
               1.0, false};
  // Realistic: Saffman-Mei against the smaller lift of Loth & Dorgan (2009) at Re_p ≈ 1-10.
  e.realistic_low = 0.5, e.realistic_high = 1.0;
  e.max_strength = 1.0;  // the multiplier of Saffman-Mei's lift: 1 is its full value
  e.check = [](const EffectSetting& s, const Case& c) {
    if (s.strength <= 0.0 || s.strength > 10.0)
      throw InputError("key 'effects.lift.strength' must be in (0, 10] (a multiplier of the lift)");
    if (!c.fluid.enabled) throw InputError("key 'effects.lift.enabled': lift needs the liquid (fluid.enabled = true)");
  };
  e.fluid_force = [](const EffectSetting& s, const Case&) { return make_mei_lift(s.strength); };
  return e;
}

}  // namespace cohesim
