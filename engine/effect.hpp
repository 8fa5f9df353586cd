// Effects the paper's model leaves out (shared/PHYSICS.md, "Effects the paper's model leaves out"), each a
// switchable model with a physical strength: `effects.<name>.enabled` (off by default) and
// `effects.<name>.strength`. Each effect is one file that gives its EffectInfo and acts where it belongs
// (a force model, the contact law, the packing, the camera), and one line in the registry (effects.cpp).
// When off, an effect adds nothing to a step. Measurement-side effects act on how an experiment is filmed
// and read (`cohesim synth`), not on the simulation.
#pragma once

#include <string>
#include <vector>

namespace cohesim {

struct EffectInfo {
  std::string name;      // the case key's middle part: effects.<name>.strength
  std::string what;      // what it models, one line
  std::string unit;      // of the strength
  double default_strength;
  bool measurement;      // acts on the camera and the reading, not on the simulation
};

const std::vector<EffectInfo>& effect_registry();
struct Case;
// The rolling friction coefficient a case's contacts use: the rolling_resistance effect's strength when it
// is on, else contact.rolling_friction.
double rolling_friction_of(const Case& c);
const EffectInfo* find_effect(const std::string& name);  // nullptr when unknown

}  // namespace cohesim
