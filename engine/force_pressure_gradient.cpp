// Pressure-gradient force of the dynamic pressure, F = −V_p ∇p (CFDEMcoupling gradPForce, model A).
#include <numbers>

#include "engine/case.hpp"
#include "engine/fluid_force.hpp"

namespace cohesim {
namespace {

class PressureGradientForce final : public FluidForce {
 public:
  std::string name() const override { return "pressure_gradient"; }
  Vec3 force(const ParticleState& p, const ParticleFlow& f, const LiquidProperties&) override {
    return f.pressure_gradient * (-4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius);
  }
};

}  // namespace

FluidForceInfo pressure_gradient_info() {
  return {"pressure_gradient", "coupling.pressure_gradient", "F = -V_p grad p (dynamic pressure)",
          [](const Case& c) -> std::unique_ptr<FluidForce> {
            if (!c.coupling.pressure_gradient) return nullptr;
            return std::make_unique<PressureGradientForce>();
          }};
}

}  // namespace cohesim
