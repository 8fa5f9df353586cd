// Buoyancy deficit: the experiment's particles carry less of the Archimedes force −ρ_f V_p g than the case
// gives them, F = s ρ_f V_p g on top of the case's buoyancy (s = 1: none at all, as in CFDEMcoupling's model A
// without its Archimedes force model, the paper's runs; s < 0: more than the case's). A model error rather
// than a physical effect: no real experiment has it, so a diagnosis takes it only when it is named, never in
// `all`, and a withheld-effect benchmark never draws it. A particle density error moves the same force.
#include <cmath>
#include <numbers>

#include "engine/case.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/fluid_force.hpp"

namespace cohesim {
namespace {

class BuoyancyDeficit final : public FluidForce {
 public:
  explicit BuoyancyDeficit(double fraction) : fraction_(fraction) {}
  std::string name() const override { return "buoyancy_deficit"; }
  double archimedes_share() const override { return -fraction_; }
  Vec3 force(const ParticleState& p, const ParticleFlow&, const LiquidProperties& l) override {
    return l.gravity * (fraction_ * l.density * 4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius);
  }

 private:
  double fraction_;
};

}  // namespace

EffectInfo buoyancy_deficit_effect() {
  EffectInfo e{"buoyancy_deficit",
               "less buoyancy than the case's, F = s rho_f V_p g (s = 1: none, the paper's model A without Archimedes)",
               "", 1.0, false};
  e.two_sided = true;
  e.max_strength = 1.0;  // all of the buoyancy taken away
  e.named_only = true;
  // (a particle or liquid density error changes the net weight (ρ_p − ρ_f) V g the same way)
  e.acts_through = {"particles.density", "fluid.density", "coupling.buoyancy"};
  e.check = [](const EffectSetting& s, const Case& c) {
    if (!std::isfinite(s.strength) || s.strength < -1.0 || s.strength > 1.0 || s.strength == 0.0)
      throw InputError(
          "key 'effects.buoyancy_deficit.strength' must be in [-1, 1] and not 0 (the fraction of the "
          "buoyancy taken away)");
    if (!c.fluid.enabled || !c.coupling.buoyancy)
      throw InputError(
          "key 'effects.buoyancy_deficit.enabled': the case has no buoyancy to take away "
          "(coupling.buoyancy = false or fluid.enabled = false)");
  };
  e.fluid_force = [](const EffectSetting& s, const Case&) -> std::unique_ptr<FluidForce> {
    return std::make_unique<BuoyancyDeficit>(s.strength);
  };
  return e;
}

}  // namespace cohesim
