// Camera scale error: the calibration's mm/px is off, so every length the reading measures is (1 + s) times
// the true one (a scale bar read a pixel short over 50 px is s = 0.02). Exact on a frame: a disc of radius R
// measures (1 + s) R (tests/pipeline/test_measurement_effects.cpp).
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/measurement.hpp"

namespace cohesim {

EffectInfo camera_scale_effect() {
  EffectInfo e{"camera_scale", "image scale error: the camera's true scale is (1 + s) times the calibrated one", "",
               0.02, true};
  // Realistic: a scale bar of 50-100 px read to ±1 px.
  e.realistic_low = -0.02, e.realistic_high = 0.02;
  e.two_sided = true;
  e.check = [](const EffectSetting& s, const Case&) {
    if (!(s.strength > -0.5 && s.strength < 0.5))
      throw InputError("key 'effects.camera_scale.strength' must be in (-0.5, 0.5) (a relative scale error)");
  };
  e.reading = [](const EffectSetting& s, Measurement& m) { m.scale = 1.0 + s.strength; };
  return e;
}

}  // namespace cohesim
