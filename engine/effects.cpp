// The registry of effects: one line per effect file.
#include "engine/effect.hpp"

namespace cohesim {

EffectInfo rolling_resistance_effect();

const std::vector<EffectInfo>& effect_registry() {
  static const std::vector<EffectInfo> registry = {
      rolling_resistance_effect(),
  };
  return registry;
}

const EffectInfo* find_effect(const std::string& name) {
  for (const auto& e : effect_registry())
    if (e.name == name) return &e;
  return nullptr;
}

}  // namespace cohesim
