// Linear drag, F = −c v per particle (LIGGGHTS `fix viscous`): the stand-in for the liquid in DEM-only
// runs. With c = m g′ / v_t a lone particle settles at v_t, e.g. c = 6.04e-6 N·s/m gives the Di Felice
// terminal velocity 0.0194 m/s of an 85 °C particle under the reduced gravity g′ = g(1 − ρ_f/ρ_p).
#include "engine/case.hpp"
#include "engine/force_model.hpp"

namespace cohesim {
namespace {

class LinearDrag final : public ForceModel {
 public:
  explicit LinearDrag(double c) : c_(c) {}
  std::string name() const override { return "linear_drag"; }
  bool fluid() const override { return true; }
  void add(const Particles& p, size_t begin, size_t end, std::vector<Vec3>& force, std::vector<Vec3>&) const override {
    for (size_t i = begin; i < end; ++i) force[i] -= p.velocity[i] * c_;
  }

 private:
  double c_;
};

}  // namespace

std::unique_ptr<ForceModel> make_linear_drag(double c) { return std::make_unique<LinearDrag>(c); }

ForceModelInfo linear_drag_info() {
  return {"linear_drag", "dem.linear_drag", "F = -c v per particle, a stand-in for the liquid",
          [](const Case& c) -> std::unique_ptr<ForceModel> {
            if (c.dem.linear_drag <= 0.0) return nullptr;
            return make_linear_drag(c.dem.linear_drag);
          }};
}

}  // namespace cohesim
