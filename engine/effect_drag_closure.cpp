// An alternative dense drag closure: Beetstra, van der Hoef & Kuipers (2007, AIChE J. 53, eq. 16), fitted to
// lattice-Boltzmann simulations of random arrays up to φ = 0.6, where Di Felice's voidage function is an
// extrapolation of fluidised-bed data. In CFDEMcoupling's model-A normalisation (BeetstraDrag):
//   β = 3π μ d ε F(ε, Re),   Re = d ε |u_r| / ν,   φ = 1 − ε,
//   F = 10φ/ε² + ε²(1 + 1.5√φ) + 0.413 Re/(24ε²) · (1/ε + 3εφ + 8.4 Re^−0.343) / (1 + 10^(3φ) Re^(−(1+4φ)/2)).
// F → 1 (Stokes) as φ, Re → 0. The strength w blends the two: β = (1 − w) β_case + w β_Beetstra, so that a
// diagnosis can fit how far the closure moves (w = 1: Beetstra's alone).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/case.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/fluid_force.hpp"

namespace cohesim {

double beetstra_f(double eps, double re) {
  const double phi = std::clamp(1.0 - eps, 1e-12, 1.0 - 1e-12);
  re = std::max(re, 1e-12);
  return 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi)) +
         0.413 * re / (24.0 * eps * eps) * (1.0 / eps + 3.0 * eps * phi + 8.4 * std::pow(re, -0.343)) /
             (1.0 + std::pow(10.0, 3.0 * phi) * std::pow(re, -0.5 * (1.0 + 4.0 * phi)));
}

namespace {

class BlendedBeetstra final : public DragModel {
 public:
  BlendedBeetstra(double weight, std::unique_ptr<DragModel> base) : weight_(weight), base_(std::move(base)) {}
  std::string name() const override { return "beetstra"; }
  double coefficient(const ParticleState& p, const ParticleFlow& f, const LiquidProperties& l) const override {
    const double d = 2.0 * p.radius, eps = f.void_fraction, nu = l.viscosity / l.density;
    const double re = d * eps * norm(f.velocity - p.velocity) / nu;
    const double beetstra = 3.0 * std::numbers::pi * l.viscosity * d * eps * beetstra_f(eps, re);
    return weight_ * beetstra + (base_ && weight_ < 1.0 ? (1.0 - weight_) * base_->coefficient(p, f, l) : 0.0);
  }

 private:
  double weight_;
  std::unique_ptr<DragModel> base_;
};

}  // namespace

EffectInfo drag_closure_effect() {
  EffectInfo e{"drag_closure",
               "Beetstra et al. (2007) dense drag closure, blended with the case's: (1 - w) beta + w beta_Beetstra", "",
               1.0, false};
  // Realistic: Di Felice's closure, extrapolated to φ = 0.6, and Beetstra's, fitted there to
  // lattice-Boltzmann arrays, bracket the drag of a packed blob (a weight of 0 is the case itself).
  e.realistic_low = 0.05, e.realistic_high = 1.0;
  e.max_strength = 1.0;  // a blend weight: 1 is Beetstra's closure alone
  e.check = [](const EffectSetting& s, const Case& c) {
    if (s.strength <= 0.0 || s.strength > 1.0)
      throw InputError("key 'effects.drag_closure.strength' must be in (0, 1] (the weight of Beetstra's closure)");
    if (!c.fluid.enabled)
      throw InputError("key 'effects.drag_closure.enabled': a drag closure needs the liquid (fluid.enabled = true)");
  };
  e.drag = [](const EffectSetting& s, const Case&, std::unique_ptr<DragModel> base) -> std::unique_ptr<DragModel> {
    return std::make_unique<BlendedBeetstra>(s.strength, std::move(base));
  };
  return e;
}

}  // namespace cohesim
