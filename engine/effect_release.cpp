// Release disturbance: the sampler tube is pulled up out of the liquid to release the blob, and the liquid
// it drags with it does not stop at once. Modelled at t = 0 as the boundary layer the withdrawal leaves on
// both sides of the tube's wall (radius R_s = particles.blob_diameter/2, over the tube's height and the
// liquid above it): an upward velocity U (1 − |r − R_s|/ℓ) within a layer ℓ of the wall, the Rayleigh/Stokes
// first-problem layer of a wall set moving at U. The particles in that layer start with the liquid's
// velocity; the first pressure projection of the liquid makes the field divergence-free (the return flow).
// Strength: the withdrawal speed U, m/s. Option `layer`: ℓ, m (√(νt) ≈ 0.9 mm after 1 s of withdrawal).
#include <algorithm>
#include <cmath>

#include "engine/case.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/fluid_solver.hpp"
#include "engine/release_state.hpp"

namespace cohesim {
namespace {

// Upward speed of the disturbance at (x, y, z), m/s.
double withdrawal_speed(const BlobSpec& b, double speed, double layer, double x, double y, double z) {
  if (z < b.bottom_z) return 0.0;
  const double r = std::hypot(x - b.center_x, y - b.center_y), rs = 0.5 * b.cylinder_diameter;
  return speed * std::max(0.0, 1.0 - std::abs(r - rs) / layer);
}

}  // namespace

EffectInfo release_effect() {
  EffectInfo e{"release",
               "liquid motion left by the sampler's withdrawal: an upward wall layer U (1 - |r - R_s|/l) at t = 0",
               "m/s", 0.05, false};
  // Realistic: a sampler tube drawn up by hand, 10-30 mm in 0.2-1 s.
  e.realistic_low = 0.01, e.realistic_high = 0.1;
  e.options = {{"layer", "m", "thickness of the layer the withdrawal leaves on each side of the sampler's wall", 1e-3}};
  e.check = [](const EffectSetting& s, const Case& c) {
    if (s.strength < -1.0 || s.strength > 1.0)
      throw InputError("key 'effects.release.strength' must be in [-1, 1] m/s (the withdrawal speed)");
    if (s.option("layer") <= 0.0 || s.option("layer") > 0.5 * c.particles.blob_diameter)
      throw InputError("key 'effects.release.layer' must be in (0, particles.blob_diameter/2]");
  };
  e.release = [](const EffectSetting& s, const Case&, ReleaseState& st) {
    const double u = s.strength, layer = s.option("layer");
    for (size_t i = 0; i < st.position.size(); ++i) {
      const Vec3& x = st.position[i];
      st.velocity[i].z += withdrawal_speed(st.blob, u, layer, x.x, x.y, x.z);
    }
    if (!st.liquid) return;
    const Grid& g = st.liquid->grid();
    ScalarField& w = st.liquid->velocity(2);
    const auto n = w.extent();  // faces normal to z: (nx, ny, nz + 1); face k sits at z = k dz
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i)
          w(i, j, k) += withdrawal_speed(st.blob, u, layer, (i + 0.5) * g.dx, (j + 0.5) * g.dy, k * g.dz);
  };
  return e;
}

}  // namespace cohesim
