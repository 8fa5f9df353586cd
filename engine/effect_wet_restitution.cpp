// Wet restitution: a collision in a liquid loses more energy the slower it is, through the film it must
// squeeze out; Legendre et al. (2006) fit e/e_dry = exp(−St_c/St) with St_c = 35 (St = ρ_p d v/(9μ) for a
// sphere on a wall). Each particle contact takes its Stokes number St = m* v_impact/(6πμR*²) at first touch
// and keeps the damping of that restitution until it opens (contact_hertz.hpp, wet_gamma_factor). Walls
// keep contact.restitution. Strength: St_c. Option `dry_restitution`: e_dry.
#include "engine/case.hpp"
#include "engine/contact_law.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"

namespace cohesim {

EffectInfo wet_restitution_effect() {
  EffectInfo e{"wet_restitution", "restitution falling with the collision Stokes number, e = e_dry exp(-St_c/St)", "",
               35.0, false};
  // Realistic: the critical Stokes number of Gondret et al. (2002) and Joseph et al. (2001),
  // about 10, to Legendre et al.'s (2006) fitted 35.
  e.realistic_low = 10.0, e.realistic_high = 35.0;
  e.options = {{"dry_restitution", "", "restitution of the same impact in air, e_dry in (0, 1]", 0.9}};
  e.check = [](const EffectSetting& s, const Case&) {
    if (s.strength <= 0.0)
      throw InputError("key 'effects.wet_restitution.strength' must be > 0 (the critical Stokes number)");
    const double e = s.option("dry_restitution");
    if (e <= 0.0 || e > 1.0) throw InputError("key 'effects.wet_restitution.dry_restitution' must be in (0, 1]");
  };
  e.contact = [](const EffectSetting& s, const Case& c, ContactLaw& law) {
    law.wet_critical_stokes = s.strength;
    law.wet_dry_restitution = s.option("dry_restitution");
    law.wet_viscosity = c.fluid.viscosity;
  };
  return e;
}

}  // namespace cohesim
