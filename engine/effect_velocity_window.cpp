// Velocity window: a velocity table's v = s/t may be read per 0.2-s interval, from the release, or nearly
// instantaneously (docs/effects.md); the table says which, but the reading may have used another. This one
// reads v(t) = (z(t − W) − z(t))/W. Exact: on a front at constant acceleration a, v(t) = a (t − W/2).
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/measurement.hpp"

namespace cohesim {

EffectInfo velocity_window_effect() {
  EffectInfo e{"velocity_window",
               "window of the v = s/t reading: v over the last W seconds instead of the table's own quantity", "s", 0.1,
               true};
  // Realistic: from one frame at 25 fps to the table's own 0.2-s interval.
  e.realistic_low = 0.04, e.realistic_high = 0.2;
  e.velocity_reading = true, e.bounded_by_table_spacing = true;
  e.check = [](const EffectSetting& s, const Case&) {
    if (!(s.strength >= 0.0 && s.strength <= 1.0))
      throw InputError("key 'effects.velocity_window.strength' must be in [0, 1] s");
  };
  e.reading = [](const EffectSetting& s, Measurement& m) { m.velocity_window = s.strength; };
  return e;
}

}  // namespace cohesim
