// The registry of effects: one line per effect file; and the hooks of a case's active effects.
#include <stdexcept>

#include "engine/case.hpp"
#include "engine/contact_law.hpp"
#include "engine/effect.hpp"
#include "engine/fluid_force.hpp"
#include "engine/measurement.hpp"

namespace cohesim {

EffectInfo added_mass_effect();
EffectInfo basset_effect();
EffectInfo lift_effect();
EffectInfo lubrication_effect();
EffectInfo wet_restitution_effect();
EffectInfo rolling_resistance_effect();
EffectInfo cohesion_range_effect();
EffectInfo polydispersity_effect();
EffectInfo drag_closure_effect();
EffectInfo release_effect();
EffectInfo wall_friction_effect();
EffectInfo camera_scale_effect();
EffectInfo camera_perspective_effect();
EffectInfo threshold_bias_effect();
EffectInfo time_origin_effect();
EffectInfo frame_jitter_effect();
EffectInfo velocity_window_effect();
EffectInfo buoyancy_deficit_effect();

const std::vector<EffectInfo>& effect_registry() {
  static const std::vector<EffectInfo> registry = {
      added_mass_effect(),
      basset_effect(),
      lift_effect(),
      lubrication_effect(),
      wet_restitution_effect(),
      rolling_resistance_effect(),
      cohesion_range_effect(),
      polydispersity_effect(),
      drag_closure_effect(),
      release_effect(),
      wall_friction_effect(),
      buoyancy_deficit_effect(),
      camera_scale_effect(),
      camera_perspective_effect(),
      threshold_bias_effect(),
      time_origin_effect(),
      frame_jitter_effect(),
      velocity_window_effect(),
  };
  return registry;
}

const EffectInfo* find_effect(const std::string& name) {
  for (const auto& e : effect_registry())
    if (e.name == name) return &e;
  return nullptr;
}

double EffectSetting::option(const std::string& name) const {
  for (const auto& [key, value] : options)
    if (key == name) return value;
  throw std::logic_error("effect option '" + name + "' is not declared");
}

std::vector<ActiveEffect> active_effects(const Case& c) {
  std::vector<ActiveEffect> on;
  for (const EffectInfo& e : effect_registry())
    if (const EffectSetting* s = c.effect_setting(e.name)) on.push_back({&e, s});
  return on;
}

void check_effects(const Case& c) {
  for (const auto& [e, s] : active_effects(c))
    if (e->check) e->check(*s, c);
}

void apply_contact_effects(const Case& c, ContactLaw& law) {
  for (const auto& [e, s] : active_effects(c))
    if (e->contact) e->contact(*s, c, law);
}

void apply_blob_effects(const Case& c, BlobSpec& blob) {
  for (const auto& [e, s] : active_effects(c))
    if (e->blob) e->blob(*s, c, blob);
}

std::vector<std::unique_ptr<FluidForce>> effect_fluid_forces(const Case& c) {
  std::vector<std::unique_ptr<FluidForce>> forces;
  for (const auto& [e, s] : active_effects(c))
    if (e->fluid_force) forces.push_back(e->fluid_force(*s, c));
  return forces;
}

std::unique_ptr<DragModel> apply_drag_effects(const Case& c, std::unique_ptr<DragModel> drag) {
  for (const auto& [e, s] : active_effects(c))
    if (e->drag) drag = e->drag(*s, c, std::move(drag));
  return drag;
}

void apply_release_effects(const Case& c, ReleaseState& state) {
  for (const auto& [e, s] : active_effects(c))
    if (e->release) e->release(*s, c, state);
}

Measurement measurement_of(const Case& c) {
  Measurement m;
  m.seed = uint64_t(c.run.seed);
  for (const auto& [e, s] : active_effects(c))
    if (e->reading) e->reading(*s, m);
  return m;
}

}  // namespace cohesim
