// Polydispersity: the swollen particles are not all alike — the paper's 85 °C particles span d = 510–530 µm
// and ρ = 853–867 kg/m³ (docs/effects.md), ±6% in a single particle's settling speed. The blob is packed
// from diameters and densities drawn uniformly about the nominal ones (packing.hpp, draw_particle_sizes):
// mean the nominal value, relative standard deviation the strength (diameter) and the option (density).
// Defaults: the paper's ranges read as uniform, (20/520)/√12 = 0.011 and (14/860)/√12 = 0.0047.
#include <cmath>

#include "engine/case.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/packing.hpp"

namespace cohesim {

EffectInfo polydispersity_effect() {
  EffectInfo e{"polydispersity", "spread of particle diameter and density (uniform, relative standard deviations)", "",
               0.011, false};
  // Realistic: the paper's 510-530 µm read as uniform, (20/520)/√12, to a 5% sieve fraction.
  e.realistic_low = 0.011, e.realistic_high = 0.05;
  e.options = {{"density_spread", "", "relative standard deviation of the particle density", 0.0047}};
  e.check = [](const EffectSetting& s, const Case& c) {
    if (s.strength < 0.0 || s.strength > 0.2)
      throw InputError("key 'effects.polydispersity.strength' must be in [0, 0.2] (relative sd of the diameter)");
    const double rho = s.option("density_spread");
    if (rho < 0.0 || rho > 0.2) throw InputError("key 'effects.polydispersity.density_spread' must be in [0, 0.2]");
    if (c.init_from_csv())
      throw InputError("key 'effects.polydispersity.enabled': a particle file (particles.init) sets its own sizes");
    const double a = std::sqrt(3.0);
    check_dem_time_step(c.time.dem_dt, 0.5 * c.particles.diameter * (1.0 - a * s.strength),
                        c.particles.density * (1.0 + a * rho), c.contact.youngs_modulus, c.contact.poisson);
  };
  e.blob = [](const EffectSetting& s, const Case&, BlobSpec& blob) {
    blob.diameter_spread = s.strength;
    blob.density_spread = s.option("density_spread");
  };
  return e;
}

}  // namespace cohesim
