// The registries of drag closures and of the liquid's other forces: one line per model file.
#include "engine/case.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/fluid_force.hpp"

namespace cohesim {

DragModelInfo difelice_drag_info();
FluidForceInfo pressure_gradient_info();
FluidForceInfo viscous_force_info();
FluidForceInfo buoyancy_info();

const std::vector<DragModelInfo>& drag_model_registry() {
  static const std::vector<DragModelInfo> registry = {
      difelice_drag_info(),
  };
  return registry;
}

const std::vector<FluidForceInfo>& fluid_force_registry() {
  static const std::vector<FluidForceInfo> registry = {
      pressure_gradient_info(),
      viscous_force_info(),
      buoyancy_info(),
  };
  return registry;
}

std::unique_ptr<DragModel> make_drag_model(const std::string& name) {
  if (name == "none") return nullptr;
  std::string known = "none";
  for (const auto& info : drag_model_registry()) {
    if (info.name == name) return info.make();
    known += ", " + info.name;
  }
  throw InputError("key 'coupling.drag' = \"" + name + "\": unknown drag model (known: " + known + ")");
}

std::vector<std::unique_ptr<FluidForce>> make_fluid_forces(const Case& c) {
  std::vector<std::unique_ptr<FluidForce>> forces;
  for (const auto& info : fluid_force_registry())
    if (auto f = info.make(c)) forces.push_back(std::move(f));
  for (auto& f : effect_fluid_forces(c)) forces.push_back(std::move(f));  // added mass, Basset, lift
  return forces;
}

}  // namespace cohesim
