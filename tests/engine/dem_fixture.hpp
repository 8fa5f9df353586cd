// A small world for engine tests: spheres, a contact law, walls and body forces, one call each.
#pragma once

#include <memory>
#include <vector>

#include "engine/dem_solver.hpp"
#include "engine/material.hpp"

namespace cohesim::test {

// The paper's 85 °C particle.
constexpr double kRadius = 265e-6, kDensity = 853.0, kYoungs = 1e6, kPoisson = 0.3;

inline ContactLaw law(double restitution, double friction, CohesionModel cohesion = CohesionModel::none, double k = 0.0,
                      double rolling = 0.0) {
  return ContactLaw::from_material(kYoungs, kPoisson, restitution, friction, rolling, cohesion, k, false);
}

struct World {
  Particles particles;
  DemSettings settings;
  std::vector<std::unique_ptr<ForceModel>> forces;

  World(ContactLaw contact, double dt) {
    settings.contact = contact;
    settings.dt = dt;
    settings.neighbor_skin = 0.2 * kRadius;
    settings.threads = 1;
  }
  size_t add(Vec3 x, Vec3 v = {}, double r = kRadius, double rho = kDensity) {
    particles.add(x, r, rho);
    particles.velocity.back() = v;
    return particles.size() - 1;
  }
  DemSolver build() { return DemSolver(settings, particles, std::move(forces)); }
};

// Particle by id (storage order changes when the solver sorts particles).
inline size_t index_of(const Particles& p, uint32_t id) {
  for (size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == id) return i;
  return p.size();
}

}  // namespace cohesim::test
