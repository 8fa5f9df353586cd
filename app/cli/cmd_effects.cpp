// `cohesim effects`: the registered effects the paper's model leaves out, with their case keys, what each
// models, its default strength and unit, and whether it acts on the simulation, on the measurement, or is
// a model error that a diagnosis takes only when named ("model").
#include <cstdio>

#include "app/cli/commands.hpp"
#include "engine/effect.hpp"

namespace cohesim::app {

Command add_effects_command(CLI::App& app) {
  app.add_subcommand("effects", "List the effects that can be switched on (effects.<name>.enabled / .strength)");
  return [] {
    std::printf("%-22s %-9s %-10s %-8s %s\n", "effect", "acts on", "strength", "unit", "what it models");
    for (const auto& e : effect_registry()) {
      std::printf("%-22s %-9s %-10g %-8s %s\n  keys: effects.%s.enabled, effects.%s.strength\n", e.name.c_str(),
                  e.measurement  ? "camera"
                  : e.named_only ? "model"
                                 : "physics",
                  e.default_strength, e.unit.empty() ? "-" : e.unit.c_str(), e.what.c_str(), e.name.c_str(),
                  e.name.c_str());
      for (const auto& o : e.options)
        std::printf("  option: effects.%s.%s = %g %s (%s)\n", e.name.c_str(), o.name.c_str(), o.default_value,
                    o.unit.c_str(), o.doc.c_str());
    }
    return 0;
  };
}

}  // namespace cohesim::app
