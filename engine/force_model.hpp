// Forces on particles that do not come from contacts: gravity, the liquid, and their stand-ins.
//
// Each model is one file and one line in the registry (force_models.cpp), switched by its case key. The
// DEM solver calls every model once per step for each thread's range of particles, so a model must only
// touch particles in [begin, end). Models flagged `fluid` write into Particles::fluid_force, which the
// metrics report (Table 4's hydrodynamic force) and which is then added to the total force.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/particles.hpp"

namespace cohesim {

struct Case;

class ForceModel {
 public:
  virtual ~ForceModel() = default;
  virtual std::string name() const = 0;
  virtual bool fluid() const { return false; }
  // Adds the model's force and torque on particles [begin, end).
  virtual void add(const Particles& p, size_t begin, size_t end, std::vector<Vec3>& force,
                   std::vector<Vec3>& torque) const = 0;
};

struct ForceModelInfo {
  std::string name;
  std::string case_key;  // the key that switches it on or sets its strength
  std::string doc;
  std::function<std::unique_ptr<ForceModel>(const Case&)> make;  // nullptr when the case leaves it off
};

const std::vector<ForceModelInfo>& force_model_registry();
std::vector<std::unique_ptr<ForceModel>> make_force_models(const Case& c);

// Models also used directly (the blob preparation).
std::unique_ptr<ForceModel> make_gravity(const Vec3& g);
std::unique_ptr<ForceModel> make_linear_drag(double coefficient);

}  // namespace cohesim
