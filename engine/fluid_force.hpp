// The liquid's forces on a particle, one model per file, each switched by its case key (the registry is
// fluid_forces.cpp). At each coupling step the liquid is interpolated to every particle (ParticleFlow);
// drag closures give the coefficient β of F = β (u_f − u_p), which the liquid takes back implicitly; the
// other forces (pressure gradient, viscous, buoyancy, and the effects added later) are explicit.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/vec3.hpp"

namespace cohesim {

struct Case;

struct LiquidProperties {
  double density = 700.0;       // kg/m³
  double viscosity = 0.591e-3;  // Pa·s
  Vec3 gravity{0, 0, -9.81};    // m/s²
};

// The liquid at one particle, interpolated from the grid.
struct ParticleFlow {
  Vec3 velocity;  // m/s, u_f
  double void_fraction = 1.0;
  Vec3 pressure_gradient;   // Pa/m, of the dynamic pressure
  Vec3 velocity_laplacian;  // 1/(m·s), ∇²u
  Vec3 vorticity;           // 1/s, ∇×u (computed only when a force needs it)
};

struct ParticleState {
  double radius, mass;
  Vec3 velocity;
  uint32_t id = 0;  // stable identity, for forces with a memory
};

class DragModel {
 public:
  virtual ~DragModel() = default;
  virtual std::string name() const = 0;
  // β in F = β (u_f − u_p), N·s/m.
  virtual double coefficient(const ParticleState& p, const ParticleFlow& f, const LiquidProperties& l) const = 0;
};

class FluidForce {
 public:
  virtual ~FluidForce() = default;
  virtual std::string name() const = 0;
  // The force at a coupling step. Called once per particle per step, in parallel over particles: a force
  // with a memory (history, previous velocities) keeps it by ParticleState::id, sized in begin_step.
  virtual Vec3 force(const ParticleState& p, const ParticleFlow& f, const LiquidProperties& l) = 0;
  // Before the step's force() calls: the particle count, the time of the new liquid state and the step.
  virtual void begin_step(size_t /*particles*/, double /*time*/, double /*dt*/) {}
  // Mass the liquid adds to the particle's translation, kg; the DEM integrates it implicitly. A force that
  // adds any says so in adds_mass().
  virtual bool adds_mass() const { return false; }
  virtual double added_mass(const ParticleState&, const ParticleFlow&, const LiquidProperties&) const { return 0.0; }
  virtual bool needs_vorticity() const { return false; }
  // The multiple of the Archimedes force −ρ_f V_p g this force is (buoyancy 1, buoyancy_deficit −s; others 0):
  // metrics.csv reports the liquid's force without it.
  virtual double archimedes_share() const { return 0.0; }
  // The memory, for checkpoints.
  virtual void save(class BinaryWriter&) const {}
  virtual void load(class BinaryReader&) {}
};

struct DragModelInfo {
  std::string name, doc;
  std::function<std::unique_ptr<DragModel>()> make;
};
struct FluidForceInfo {
  std::string name, case_key, doc;
  std::function<std::unique_ptr<FluidForce>(const Case&)> make;  // nullptr when the case leaves it off
};

const std::vector<DragModelInfo>& drag_model_registry();
const std::vector<FluidForceInfo>& fluid_force_registry();
std::unique_ptr<DragModel> make_drag_model(const std::string& name);  // nullptr for "none"; throws if unknown
std::vector<std::unique_ptr<FluidForce>> make_fluid_forces(const Case& c);

}  // namespace cohesim
