// Frame-timing jitter: a camera's frames are not exactly 1/fps apart (rolling shutter, dropped or doubled
// frames in the recording), so a frame stamped t shows the state at t + e, e drawn from N(0, s²) per frame,
// seeded. Exact: the reading of frame f is that of time t_f + e_f.
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/measurement.hpp"

namespace cohesim {

EffectInfo frame_jitter_effect() {
  EffectInfo e{"frame_jitter", "standard deviation of the frames' true times about their nominal ones", "s", 0.004,
               true};
  // Realistic: a consumer camera's frame timing at 25 fps.
  e.realistic_low = 0.001, e.realistic_high = 0.004;
  e.shifts_mean = false;
  e.check = [](const EffectSetting& s, const Case&) {
    if (!(s.strength >= 0.0 && s.strength < 0.1))
      throw InputError("key 'effects.frame_jitter.strength' must be in [0, 0.1) s");
  };
  e.reading = [](const EffectSetting& s, Measurement& m) { m.frame_jitter = s.strength; };
  return e;
}

}  // namespace cohesim
