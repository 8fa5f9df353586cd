// Non-contact cohesion: SJKR's energy density k acting over the surfaces closer than a range D, as a
// liquid bridge or a swollen, hairy surface does — F = 2πkR*(D − h) across a gap h < D, 2πkR*D added in
// contact (derivation in near_pair.hpp). Two particles released at rest within D come together; beyond D
// they do not. Strength: the range D, m.
#include "engine/case.hpp"
#include "engine/contact_law.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"

namespace cohesim {

EffectInfo cohesion_range_effect() {
  EffectInfo e{"cohesion_range",
               "cohesion k acting across gaps up to a range D (liquid-bridge-like), F = 2 pi k R* (D - h)", "m", 1e-6,
               false};
  // Realistic: a swollen polymer surface's layer, 0.1-2 µm.
  e.realistic_low = 1e-7, e.realistic_high = 2e-6;
  e.check = [](const EffectSetting& s, const Case& c) {
    if (s.strength <= 0.0 || s.strength > 0.5 * c.dem.neighbor_skin)
      throw InputError(
          "key 'effects.cohesion_range.strength' must be in (0, dem.neighbor_skin/2]: the neighbour list holds pairs "
          "only that near");
    if (c.cohesion.model == "none")
      throw InputError(
          "key 'effects.cohesion_range.enabled': the cohesion range needs a cohesion model (cohesion.model)");
  };
  e.contact = [](const EffectSetting& s, const Case&, ContactLaw& law) { law.cohesion_range = s.strength; };
  return e;
}

}  // namespace cohesim
