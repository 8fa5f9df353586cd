// Effects the paper's model leaves out (docs/effects.md), each a
// switchable model with a physical strength: `effects.<name>.enabled` (off by default),
// `effects.<name>.strength`, and the effect's own options `effects.<name>.<option>`.
//
// Each effect is one file (effect_<name>.cpp) that gives its EffectInfo, and one line in the registry
// (effects.cpp). The EffectInfo carries the hooks through which the effect acts, each where it belongs:
// the contact law, the blob's packing, the liquid's forces on the particles, the drag closure, the state at
// the release, or the camera and the reading of an experiment (Measurement). The engine calls the hooks of
// the effects a case switches on and nothing else, so an effect that is off costs nothing. Measurement-side
// effects act on how an experiment is filmed and read (`cohesim synth`, and the filmed runs a diagnosis
// compares with it), not on the simulation.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace cohesim {

struct Case;
struct ContactLaw;
struct BlobSpec;
struct Measurement;
class FluidForce;
class DragModel;
class ReleaseState;

// The settings of one effect in a case (Case::effects).
struct EffectSetting {
  bool enabled = false;
  double strength = 0.0;
  std::vector<std::pair<std::string, double>> options;  // the effect's options, in its EffectInfo's order
  double option(const std::string& name) const;         // throws std::logic_error for an undeclared option
};

struct EffectOption {
  std::string name, unit, doc;
  double default_value;
};

struct EffectInfo {
  std::string name;  // the case key's middle part: effects.<name>.strength
  std::string what;  // what it models, one line
  std::string unit;  // of the strength
  double default_strength;
  bool measurement;        // acts on the camera and the reading, not on the simulation
  bool two_sided = false;  // a strength of either sign is physical (an error of the camera or the reading)
  // The largest physical strength, where the model has one (a blend weight, a multiplier of a force whose
  // full value the theory gives); 0: none, and a diagnosis fits up to 5 x the default.
  double max_strength = 0;
  // A model error, not a physical effect (its realistic strength in an experiment is zero): a diagnosis's
  // candidate only when named, never in `all`, never drawn by a withheld-effect benchmark.
  bool named_only = false;
  // The strengths it takes in a real experiment of the paper's kind (swollen polyethylene spheres settling in
  // dodecane, filmed against a backlight at 25 fps), each effect's from its source (docs/effects.md): what a
  // withheld-effect benchmark draws from, and what a power table sets beside the detectable strength. A
  // two-sided effect's range may straddle 0. [0, 0] for a model error (named_only).
  double realistic_low = 0, realistic_high = 0;
  // Case keys whose error acts as this effect does: a diagnosis flags it alike with a candidate of the user's
  // own that changes one of them.
  std::vector<std::string> acts_through = {};
  std::vector<EffectOption> options = {};
  // What a measurement effect can be fitted on:
  bool shifts_mean = true;                // false: it only scatters the readings, leaving no shift to fit
  bool needs_frames = false;              // it acts on the images, which a velocity table does not have
  bool velocity_reading = false;          // it acts on a v = s/t reading, which a clip's depths and sizes are not
  bool bounded_by_table_spacing = false;  // a time that cannot exceed the table's shortest interval (the
                                          // window would reach past the reading before)

  // Hooks, called only for an effect that is on; an effect fills those where it acts. `check` throws
  // InputError naming the key when the strength or an option is out of range for the case.
  std::function<void(const EffectSetting&, const Case&)> check = {};
  std::function<void(const EffectSetting&, const Case&, ContactLaw&)> contact = {};
  std::function<void(const EffectSetting&, const Case&, BlobSpec&)> blob = {};
  std::function<std::unique_ptr<FluidForce>(const EffectSetting&, const Case&)> fluid_force = {};
  // Replaces the drag closure (given the case's own, which it may blend with).
  std::function<std::unique_ptr<DragModel>(const EffectSetting&, const Case&, std::unique_ptr<DragModel>)> drag = {};
  std::function<void(const EffectSetting&, const Case&, ReleaseState&)> release = {};
  std::function<void(const EffectSetting&, Measurement&)> reading = {};
};

const std::vector<EffectInfo>& effect_registry();
const EffectInfo* find_effect(const std::string& name);  // nullptr when unknown

// The effects a case switches on, in registry order, with their settings.
struct ActiveEffect {
  const EffectInfo* info;
  const EffectSetting* setting;
};
std::vector<ActiveEffect> active_effects(const Case& c);

// The hooks of a case's active effects, applied in registry order.
void check_effects(const Case& c);
void apply_contact_effects(const Case& c, ContactLaw& law);
void apply_blob_effects(const Case& c, BlobSpec& blob);
std::vector<std::unique_ptr<FluidForce>> effect_fluid_forces(const Case& c);
std::unique_ptr<DragModel> apply_drag_effects(const Case& c, std::unique_ptr<DragModel> drag);
void apply_release_effects(const Case& c, ReleaseState& state);
Measurement measurement_of(const Case& c);  // the reading with the case's measurement effects on

}  // namespace cohesim
