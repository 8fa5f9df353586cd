// Basset (history) force: the diffusion of vorticity from a sphere whose relative velocity changes
// (Boussinesq 1885, Basset 1888; the unsteady Stokes term of Maxey & Riley 1983):
//   F_B = 6 R² √(π ρ_f μ) ∫_{t−T}^{t} (dw/dτ) / √(t − τ) dτ,   w = u_f − v_p at the particle,
// over a window T: the kernel's tail is cut, as in the window models of Dorgan & Loth (2007), which keeps the
// memory finite. w is sampled at each coupling step and taken piecewise linear between samples, so the
// interval m steps back contributes (w_{n−m} − w_{n−m−1})/Δ · 2(√((m+1)Δ) − √(mΔ)) exactly; a history that
// starts at w_0 ≠ 0 adds the jump's w_0/√(t − t_0). Checked against the exact solution of a sphere released
// from rest with Stokes drag, added mass and this force (Laplace transform; tests/engine/test_effects.cpp).
// Strength: a multiplier of the coefficient (1 = Basset's). Option `window`, s.
#include <cmath>
#include <numbers>

#include "engine/binary_io.hpp"
#include "engine/case.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/fluid_force.hpp"

namespace cohesim {
namespace {

class BassetForce final : public FluidForce {
 public:
  BassetForce(double multiplier, double window) : multiplier_(multiplier), window_(window) {}
  std::string name() const override { return "basset"; }
  void begin_step(size_t n, double, double dt) override {
    if (weight_.empty() || dt != dt_) {
      dt_ = dt;
      depth_ = std::max<size_t>(1, size_t(std::llround(window_ / dt)));
      weight_.resize(depth_);
      for (size_t m = 0; m < depth_; ++m) weight_[m] = 2.0 * (std::sqrt((m + 1.0) * dt) - std::sqrt(m * dt)) / dt;
    }
    if (count_.size() != n) history_.assign(n * (depth_ + 1), Vec3{}), count_.assign(n, 0);
  }
  Vec3 force(const ParticleState& p, const ParticleFlow& f, const LiquidProperties& l) override {
    // Ring of the last depth_ + 1 samples of w; slot (count % (depth + 1)) is the newest after the push.
    const size_t ring = depth_ + 1;
    Vec3* h = history_.data() + size_t(p.id) * ring;
    uint64_t& count = count_[p.id];
    h[count % ring] = f.velocity - p.velocity;
    ++count;
    const uint64_t samples = count;  // w_0 .. w_n
    Vec3 integral{};
    const size_t intervals = size_t(std::min<uint64_t>(samples - 1, depth_));
    for (size_t m = 0; m < intervals; ++m) {
      const Vec3& newer = h[(samples - 1 - m) % ring];
      const Vec3& older = h[(samples - 2 - m) % ring];
      integral += (newer - older) * weight_[m];
    }
    if (samples - 1 < depth_) {
      // The first sample is a jump from rest at t_0, still inside the window.
      const double age = double(samples - 1) * dt_;
      if (age > 0.0) integral += h[0] * (1.0 / std::sqrt(age));
    }
    const double coefficient =
        multiplier_ * 6.0 * p.radius * p.radius * std::sqrt(std::numbers::pi * l.density * l.viscosity);
    return integral * coefficient;
  }
  void save(BinaryWriter& out) const override { out.array(history_), out.array(count_); }
  void load(BinaryReader& in) override {
    in.array(history_), in.array(count_);
    if (history_.size() != count_.size() * (depth_ + 1)) throw InputError("checkpoint: Basset history damaged");
  }

 private:
  double multiplier_, window_, dt_ = 0.0;
  size_t depth_ = 1;
  std::vector<double> weight_;
  std::vector<Vec3> history_;    // [particle id × (depth + 1)], w samples, a ring each
  std::vector<uint64_t> count_;  // samples taken, by id
};

}  // namespace

EffectInfo basset_effect() {
  EffectInfo e{"basset", "Basset history force 6 R^2 sqrt(pi rho_f mu) int dw/dtau / sqrt(t - tau), windowed", "", 1.0,
               false};
  // Realistic: at Re_p of a few the kernel decays faster than (t − τ)^(−1/2) at long times (Mei & Adrian
  // 1992), so the full windowed force is the upper end.
  e.realistic_low = 0.3, e.realistic_high = 1.0;
  e.max_strength = 1.0;  // the multiplier of the Basset-Boussinesq-Oseen history force: 1 is its full value
  e.options = {{"window", "s", "history window of the Basset kernel (the tail beyond it is cut)", 0.05}};
  e.check = [](const EffectSetting& s, const Case& c) {
    if (s.strength <= 0.0 || s.strength > 10.0)
      throw InputError("key 'effects.basset.strength' must be in (0, 10] (a multiplier of Basset's coefficient)");
    if (s.option("window") < c.time.cfd_dt || s.option("window") > 2.0)
      throw InputError("key 'effects.basset.window' must be between time.cfd_dt and 2 s");
    if (!c.fluid.enabled)
      throw InputError("key 'effects.basset.enabled': the Basset force needs the liquid (fluid.enabled = true)");
  };
  e.fluid_force = [](const EffectSetting& s, const Case&) -> std::unique_ptr<FluidForce> {
    return std::make_unique<BassetForce>(s.strength, s.option("window"));
  };
  return e;
}

}  // namespace cohesim
