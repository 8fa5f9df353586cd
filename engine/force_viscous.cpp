// Viscous force, F = V_p ∇·τ = V_p μ ∇²u (CFDEMcoupling viscForce, incompressible).
#include <numbers>

#include "engine/case.hpp"
#include "engine/fluid_force.hpp"

namespace cohesim {
namespace {

class ViscousForce final : public FluidForce {
 public:
  std::string name() const override { return "viscous"; }
  Vec3 force(const ParticleState& p, const ParticleFlow& f, const LiquidProperties& l) override {
    return f.velocity_laplacian * (4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius * l.viscosity);
  }
};

}  // namespace

FluidForceInfo viscous_force_info() {
  return {"viscous", "coupling.viscous", "F = V_p mu laplacian(u)", [](const Case& c) -> std::unique_ptr<FluidForce> {
            if (!c.coupling.viscous) return nullptr;
            return std::make_unique<ViscousForce>();
          }};
}

}  // namespace cohesim
