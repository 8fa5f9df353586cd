// The registry of force models: one line per model file.
#include "engine/case.hpp"
#include "engine/force_model.hpp"

namespace cohesim {

ForceModelInfo gravity_info();
ForceModelInfo linear_drag_info();

const std::vector<ForceModelInfo>& force_model_registry() {
  static const std::vector<ForceModelInfo> registry = {
      gravity_info(),
      linear_drag_info(),
  };
  return registry;
}

std::vector<std::unique_ptr<ForceModel>> make_force_models(const Case& c) {
  std::vector<std::unique_ptr<ForceModel>> models;
  for (const auto& info : force_model_registry())
    if (auto m = info.make(c)) models.push_back(std::move(m));
  return models;
}

}  // namespace cohesim
