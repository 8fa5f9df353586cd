// Added (virtual) mass: the liquid a particle must accelerate with it (Maxey & Riley 1983; C_m = 1/2 for
// an isolated sphere):  F = C_m ρ_f V_p (Du_f/Dt − dv_p/dt).
// The −C_m ρ_f V_p dv_p/dt part is an added mass m_a = C_m ρ_f V_p that the DEM integrates implicitly,
// (m + m_a) dv/dt = F_other + C_m ρ_f V_p Du_f/Dt, which stays stable for any C_m (an explicit dv/dt is not).
// Du_f/Dt is the liquid's acceleration along the particle's path between coupling steps,
// (u_f(t) − u_f(t − Δt))/Δt. A sphere starting from rest under a linear drag c then relaxes with
// τ = (m + m_a)/c instead of m/c (tests/engine/test_effects.cpp). Strength: C_m. Option `concentration` = 1
// applies Zuber's (1964) correction for the crowd around a particle, C_m(φ) = C_m (1 + 2φ)/(1 − φ), φ = 1 − ε.
#include <numbers>

#include "engine/binary_io.hpp"
#include "engine/case.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/fluid_force.hpp"

namespace cohesim {
namespace {

class AddedMass final : public FluidForce {
 public:
  AddedMass(double cm, bool zuber) : cm_(cm), zuber_(zuber) {}
  std::string name() const override { return "added_mass"; }
  bool adds_mass() const override { return true; }
  void begin_step(size_t n, double, double dt) override {
    if (previous_.size() != n) previous_.assign(n, Vec3{}), seen_.assign(n, 0);
    dt_ = dt;
  }
  Vec3 force(const ParticleState& p, const ParticleFlow& f, const LiquidProperties& l) override {
    const Vec3 accel = seen_[p.id] ? (f.velocity - previous_[p.id]) * (1.0 / dt_) : Vec3{};
    previous_[p.id] = f.velocity, seen_[p.id] = 1;
    return accel * added_mass(p, f, l);
  }
  double added_mass(const ParticleState& p, const ParticleFlow& f, const LiquidProperties& l) const override {
    const double phi = 1.0 - f.void_fraction;
    const double cm = zuber_ ? cm_ * (1.0 + 2.0 * phi) / (1.0 - phi) : cm_;
    return cm * l.density * 4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius;
  }
  void save(BinaryWriter& out) const override { out.array(previous_), out.array(seen_); }
  void load(BinaryReader& in) override {
    in.array(previous_), in.array(seen_);
    if (seen_.size() != previous_.size()) throw InputError("checkpoint: added-mass history damaged");
  }

 private:
  double cm_;
  bool zuber_;
  double dt_ = 1.0;
  std::vector<Vec3> previous_;  // u_f at the particle at the last step, by id
  std::vector<uint8_t> seen_;
};

}  // namespace

EffectInfo added_mass_effect() {
  EffectInfo e{"added_mass", "added mass of the liquid a particle accelerates, (m + C_m rho_f V) dv/dt", "", 0.5,
               false};
  // Realistic: C_m = 1/2 for an isolated sphere (Maxey & Riley 1983) to 1 at φ = 0.25 by Zuber's
  // C_m (1 + 2φ)/(1 − φ), the blob's solid fraction once it opens.
  e.realistic_low = 0.5, e.realistic_high = 1.0;
  e.options = {{"concentration", "",
                "1: Zuber's correction C_m (1 + 2 phi)/(1 - phi) for the local solid fraction; 0: dilute", 0.0}};
  e.check = [](const EffectSetting& s, const Case& c) {
    if (s.strength <= 0.0 || s.strength > 5.0)
      throw InputError("key 'effects.added_mass.strength' must be in (0, 5] (C_m)");
    const double z = s.option("concentration");
    if (z != 0.0 && z != 1.0) throw InputError("key 'effects.added_mass.concentration' must be 0 or 1");
    if (!c.fluid.enabled)
      throw InputError("key 'effects.added_mass.enabled': added mass needs the liquid (fluid.enabled = true)");
  };
  e.fluid_force = [](const EffectSetting& s, const Case&) -> std::unique_ptr<FluidForce> {
    return std::make_unique<AddedMass>(s.strength, s.option("concentration") == 1.0);
  };
  return e;
}

}  // namespace cohesim
