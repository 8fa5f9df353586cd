// Buoyancy, F = −ρ_f V_p g (CFDEMcoupling Archimedes): the liquid solver carries only the dynamic pressure,
// so the hydrostatic part of the pressure force is given to the particles here.
#include <numbers>

#include "engine/case.hpp"
#include "engine/fluid_force.hpp"

namespace cohesim {
namespace {

class Buoyancy final : public FluidForce {
 public:
  std::string name() const override { return "buoyancy"; }
  double archimedes_share() const override { return 1.0; }
  Vec3 force(const ParticleState& p, const ParticleFlow&, const LiquidProperties& l) override {
    return l.gravity * (-l.density * 4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius);
  }
};

}  // namespace

FluidForceInfo buoyancy_info() {
  return {"buoyancy", "coupling.buoyancy", "F = -rho_f V_p g (Archimedes)",
          [](const Case& c) -> std::unique_ptr<FluidForce> {
            if (!c.coupling.buoyancy) return nullptr;
            return std::make_unique<Buoyancy>();
          }};
}

}  // namespace cohesim
