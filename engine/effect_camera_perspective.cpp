// Perspective and refraction: the calibration treats the camera as orthographic (one scale for the whole
// blob), but a lens at distance L images a point a depth y nearer to it L/(L − y) times larger. Through the
// flat glass and the liquid of index n the paraxial rays see an effective distance L_air + L_liquid/n, which
// L stands for. Strength: 1/L, 1/m (0: orthographic). The calibrated scale stays right on the tank's mid-
// plane. Exact on a frame: a disc at depth y measures L/(L − y) times its size.
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/measurement.hpp"

namespace cohesim {

EffectInfo camera_perspective_effect() {
  EffectInfo e{
      "camera_perspective",
      "perspective of a pinhole camera at distance 1/s (refraction folded in) behind an orthographic calibration",
      "1/m", 2.0, true};
  // Realistic: a lens 0.2-0.5 m from the tank's mid-plane (refraction folded in).
  e.realistic_low = 2.0, e.realistic_high = 5.0;
  e.needs_frames = true;
  e.check = [](const EffectSetting& s, const Case&) {
    if (!(s.strength >= 0.0 && s.strength < 10.0))
      throw InputError(
          "key 'effects.camera_perspective.strength' must be in [0, 10) 1/m (one over the camera's distance)");
  };
  e.reading = [](const EffectSetting& s, Measurement& m) { m.inverse_distance = s.strength; };
  return e;
}

}  // namespace cohesim
