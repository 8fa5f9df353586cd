// Threshold bias: the blob's edge in a frame is blurred over a few pixels (focus, motion, the backlight's
// diffusion), so where a threshold cuts it sets the blob's size; a threshold b grey levels above the one the
// reading assumes moves every edge of a dark blob outwards. Exact on a frame: a disc blurred by a Gaussian of
// σ px between levels I_bg and I_blob, cut at T, has the radius where the edge profile crosses T, R + σ
// Φ⁻¹((I_bg − T)/(I_bg − I_blob)).
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/measurement.hpp"

namespace cohesim {

EffectInfo threshold_bias_effect() {
  EffectInfo e{"threshold_bias", "grey-level offset of the threshold the experiment was read with", "grey levels", 10.0, true};
  e.check = [](const EffectSetting& s, const Case&) {
    if (!(s.strength > -100.0 && s.strength < 100.0)) throw InputError("key 'effects.threshold_bias.strength' must be in (-100, 100) grey levels");
  };
  e.reading = [](const EffectSetting& s, Measurement& m) { m.threshold_bias = s.strength; };
  return e;
}

}  // namespace cohesim
