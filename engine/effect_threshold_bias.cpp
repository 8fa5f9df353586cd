// Threshold bias: the blob's edge in a frame is blurred over a few pixels (focus, motion, the backlight's
// diffusion), so where the threshold cuts the blob's contrast sets its size. The experiment's reading cut it
// b grey levels higher than the reading it is compared with (b > 0: edges cut further in, a smaller blob and a
// front that lags). Exact on a frame: a disc of contrast C blurred by a Gaussian of σ px, cut at T, has the
// radius R − σ Φ⁻¹(T/C); the bias moves it by −σ [Φ⁻¹((T + b)/C) − Φ⁻¹(T/C)]
// (tests/pipeline/test_measurement_effects.cpp). It acts on the experiment's velocity table, which was read
// with it; its clip is read afresh.
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/measurement.hpp"

namespace cohesim {

EffectInfo threshold_bias_effect() {
  EffectInfo e{"threshold_bias",
               "grey levels the experiment's reading raised its blob threshold by (b > 0: a smaller blob)", "grey",
               10.0, true};
  // Realistic: two readers' or two programs' thresholds of one blob's contrast.
  e.realistic_low = -15.0, e.realistic_high = 15.0;
  e.two_sided = true;
  e.needs_frames = true;
  e.check = [](const EffectSetting& s, const Case&) {
    if (!(s.strength > -100.0 && s.strength < 100.0))
      throw InputError("key 'effects.threshold_bias.strength' must be in (-100, 100) grey levels");
  };
  e.reading = [](const EffectSetting& s, Measurement& m) { m.threshold_bias = s.strength; };
  return e;
}

}  // namespace cohesim
