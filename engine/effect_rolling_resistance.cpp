// Rolling resistance as an effect: the contact law's rolling slot (EPSD2, rolling_epsd2.hpp: a rolling
// spring whose torque is capped at mu_r R* |F_n|; a sphere rolling on a flat then decelerates at
// (5/7) mu_r g, tests/engine/test_wall_contact.cpp). Swollen, soft particles in a liquid resist rolling;
// the paper's model has none. Strength: mu_r; when enabled it replaces contact.rolling_friction.
#include "engine/case.hpp"
#include "engine/contact_law.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"

namespace cohesim {

EffectInfo rolling_resistance_effect() {
  EffectInfo e{"rolling_resistance", "rolling resistance of the contacts (EPSD2, torque capped at mu_r R* F_n)", "",
               0.05, false};
  // Realistic: the span of DEM rolling-friction coefficients for smooth polymer spheres (Ai et al.
  // 2011, Powder Technol. 206).
  e.realistic_low = 0.01, e.realistic_high = 0.1;
  e.check = [](const EffectSetting& s, const Case&) {
    if (s.strength < 0.0) throw InputError("key 'effects.rolling_resistance.strength' must be >= 0 (mu_r)");
  };
  e.contact = [](const EffectSetting& s, const Case&, ContactLaw& law) { law.rolling_friction = s.strength; };
  return e;
}

}  // namespace cohesim
