// `cohesim effects`: the registered effects the paper's model leaves out, with their case keys, what each
// models, its default strength and unit, the range of strengths it takes in a real experiment, and whether it
// acts on the simulation, on the measurement, or is a model error that a diagnosis takes only when named
// ("model"). `--csv` prints the same as one row per effect, with what a reading can see of it, for scripts
// (the drawn withheld-effect benchmark draws from it).
#include <cstdio>
#include <memory>

#include "app/cli/commands.hpp"
#include "engine/effect.hpp"

namespace cohesim::app {
namespace {

const char* acts_on(const EffectInfo& e) { return e.measurement ? "camera" : e.named_only ? "model" : "physics"; }

void print_table() {
  std::printf("%-22s %-9s %-10s %-21s %-8s %s\n", "effect", "acts on", "strength", "realistic", "unit",
              "what it models");
  for (const auto& e : effect_registry()) {
    char range[48];
    std::snprintf(range, sizeof range, "%g to %g", e.realistic_low, e.realistic_high);
    std::printf("%-22s %-9s %-10g %-21s %-8s %s\n  keys: effects.%s.enabled, effects.%s.strength\n", e.name.c_str(),
                acts_on(e), e.default_strength, e.named_only ? "none (a model error)" : range,
                e.unit.empty() ? "-" : e.unit.c_str(), e.what.c_str(), e.name.c_str(), e.name.c_str());
    for (const auto& o : e.options)
      std::printf("  option: effects.%s.%s = %g %s (%s)\n", e.name.c_str(), o.name.c_str(), o.default_value,
                  o.unit.c_str(), o.doc.c_str());
  }
}

// One row per effect; the flags are 0 or 1. A table reading sees an effect unless it needs_frames; a clip's
// unless it is a velocity_reading; neither a shifts_mean = 0 one (it only scatters).
void print_csv() {
  std::printf(
      "effect,acts_on,unit,default_strength,realistic_low,realistic_high,two_sided,max_strength,named_only,"
      "shifts_mean,needs_frames,velocity_reading\n");
  for (const auto& e : effect_registry())
    std::printf("%s,%s,%s,%.17g,%.17g,%.17g,%d,%.17g,%d,%d,%d,%d\n", e.name.c_str(), acts_on(e), e.unit.c_str(),
                e.default_strength, e.realistic_low, e.realistic_high, int(e.two_sided), e.max_strength,
                int(e.named_only), int(e.shifts_mean), int(e.needs_frames), int(e.velocity_reading));
}

}  // namespace

Command add_effects_command(CLI::App& app) {
  auto* sub =
      app.add_subcommand("effects", "List the effects that can be switched on (effects.<name>.enabled / .strength)");
  auto csv = std::make_shared<bool>(false);
  sub->add_flag("--csv", *csv, "One row per effect, comma-separated, with what each reading can see of it");
  return [csv] {
    if (*csv)
      print_csv();
    else
      print_table();
    return 0;
  };
}

}  // namespace cohesim::app
