// Time origin: the release is read off the film to a frame or two (the sampler's lift is not an instant), so
// the times of a velocity table may start a little after (s > 0) or before the true release. Exact: every
// reading at nominal time t shows the state at t + s.
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/measurement.hpp"

namespace cohesim {

EffectInfo time_origin_effect() {
  EffectInfo e{"time_origin", "offset of the reading's time origin from the true release", "s", 0.02, true};
  // Realistic: the release read off the film to ±1 frame at 25 fps.
  e.realistic_low = -0.04, e.realistic_high = 0.04;
  e.two_sided = true;
  e.check = [](const EffectSetting& s, const Case&) {
    if (!(s.strength > -0.5 && s.strength < 0.5))
      throw InputError("key 'effects.time_origin.strength' must be in (-0.5, 0.5) s");
  };
  e.reading = [](const EffectSetting& s, Measurement& m) { m.time_origin = s.strength; };
  return e;
}

}  // namespace cohesim
