// Wall friction: the tank's glass and the sampler are not the particles' own surface; a rough or sticky wall
// holds the particles that reach it. Sets the Coulomb coefficient of particle–wall contacts (walls keep the
// particles' own μ otherwise). It acts only where particles touch a wall: the tank's base and sides, late in
// a run. Strength: μ_wall.
#include "engine/case.hpp"
#include "engine/contact_law.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"

namespace cohesim {

EffectInfo wall_friction_effect() {
  EffectInfo e{"wall_friction", "friction coefficient of particle-wall contacts (rough or sticky walls)", "", 0.6,
               false};
  // Realistic: glass against a swollen polymer, lubricated to dry.
  e.realistic_low = 0.2, e.realistic_high = 0.8;
  e.check = [](const EffectSetting& s, const Case&) {
    if (s.strength < 0.0) throw InputError("key 'effects.wall_friction.strength' must be >= 0 (mu against the walls)");
  };
  e.contact = [](const EffectSetting& s, const Case&, ContactLaw& law) { law.wall_friction = s.strength; };
  return e;
}

}  // namespace cohesim
