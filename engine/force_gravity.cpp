// Gravity: F = m g on every particle.
#include "engine/case.hpp"
#include "engine/force_model.hpp"

namespace cohesim {
namespace {

class Gravity final : public ForceModel {
 public:
  explicit Gravity(const Vec3& g) : g_(g) {}
  std::string name() const override { return "gravity"; }
  void add(const Particles& p, size_t begin, size_t end, std::vector<Vec3>& force, std::vector<Vec3>&) const override {
    for (size_t i = begin; i < end; ++i) force[i] += g_ * p.mass[i];
  }

 private:
  Vec3 g_;
};

}  // namespace

std::unique_ptr<ForceModel> make_gravity(const Vec3& g) { return std::make_unique<Gravity>(g); }

ForceModelInfo gravity_info() {
  return {"gravity", "gravity", "F = m g", [](const Case& c) -> std::unique_ptr<ForceModel> {
            const Vec3 g{c.gravity[0], c.gravity[1], c.gravity[2]};
            if (g == Vec3{}) return nullptr;
            return make_gravity(g);
          }};
}

}  // namespace cohesim
