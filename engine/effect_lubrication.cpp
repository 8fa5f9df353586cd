// Normal lubrication between near particles: the squeeze film the 1-mm liquid grid cannot resolve,
// F = 6πμR*² v_n / h for gaps h below a cut-off, regularised at a minimum gap (roughness) that also holds in
// contact (the formula and its source: near_pair.hpp). Two spheres approaching under it alone slow as
// v(h) = v_0 − (6πμR*²/m*) ln(h_0/h) (tests/engine/test_effects.cpp). Strength: the cut-off gap h_cut, m.
#include "engine/case.hpp"
#include "engine/contact_law.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"

namespace cohesim {

EffectInfo lubrication_effect() {
  EffectInfo e{"lubrication", "normal lubrication 6 pi mu R*^2 v_n / h between near particles, up to a cut-off gap",
               "m", 2.5e-5, false};
  // Realistic: from twice the roughness gap to 0.2 R (53 µm), beyond which the liquid grid's drag
  // carries the squeeze film.
  e.realistic_low = 5e-6, e.realistic_high = 5e-5;
  e.options = {{"min_gap", "m",
                "gap at which the lubrication force stops growing (surface roughness; also used in contact)", 2.5e-6}};
  e.check = [](const EffectSetting& s, const Case& c) {
    if (s.strength <= 0.0 || s.strength > 0.5 * c.dem.neighbor_skin)
      throw InputError(
          "key 'effects.lubrication.strength' must be in (0, dem.neighbor_skin/2]: the neighbour list holds pairs only "
          "that near");
    if (s.option("min_gap") <= 0.0 || s.option("min_gap") >= s.strength)
      throw InputError(
          "key 'effects.lubrication.min_gap' must be > 0 and below the cut-off gap (effects.lubrication.strength)");
  };
  e.contact = [](const EffectSetting& s, const Case& c, ContactLaw& law) {
    law.lubrication_viscosity = c.fluid.viscosity;
    law.lubrication_cutoff = s.strength;
    law.lubrication_min_gap = s.option("min_gap");
  };
  return e;
}

}  // namespace cohesim
