// Particle state, structure of arrays. Storage order changes when the neighbour search sorts particles
// spatially; `id` is the stable identity (0..N−1, the order of creation).
#pragma once

#include <cstdint>
#include <numbers>
#include <vector>

#include "engine/vec3.hpp"

namespace cohesim {

struct Particles {
  std::vector<Vec3> position;          // m
  std::vector<Vec3> velocity;          // m/s
  std::vector<Vec3> angular_velocity;  // rad/s
  std::vector<Vec3> force;             // N, total of the last force evaluation
  std::vector<Vec3> torque;            // N·m, total of the last force evaluation
  std::vector<Vec3> fluid_force;       // N, the part of `force` from the liquid or its stand-in
  std::vector<double> radius;          // m
  std::vector<double> density;         // kg/m³
  std::vector<double> mass;            // kg, (4/3)πR³ρ
  std::vector<double> inv_mass;        // 1/kg
  std::vector<double> inv_inertia;     // 1/(kg·m²), of I = (2/5) m R²
  std::vector<uint32_t> id;
  uint64_t permutations = 0;  // how many times permute() has reordered the arrays

  size_t size() const { return position.size(); }

  void add(const Vec3& x, double r, double rho) {
    id.push_back(uint32_t(position.size()));
    position.push_back(x);
    velocity.push_back({});
    angular_velocity.push_back({});
    force.push_back({});
    torque.push_back({});
    fluid_force.push_back({});
    radius.push_back(r);
    density.push_back(rho);
    mass.push_back(4.0 / 3.0 * std::numbers::pi * r * r * r * rho);
    inv_mass.push_back(1.0 / mass.back());
    inv_inertia.push_back(1.0 / (0.4 * mass.back() * r * r));
  }

  // Recomputes the derived inverse mass and inertia from mass and radius.
  void derive() {
    inv_mass.resize(size());
    inv_inertia.resize(size());
    for (size_t i = 0; i < size(); ++i) {
      inv_mass[i] = 1.0 / mass[i];
      inv_inertia[i] = 1.0 / (0.4 * mass[i] * radius[i] * radius[i]);
    }
  }

  // Reorders every array: new[i] = old[order[i]].
  void permute(const std::vector<uint32_t>& order) {
    auto apply = [&](auto& v) {
      auto old = v;
      for (size_t i = 0; i < order.size(); ++i) v[i] = old[order[i]];
    };
    apply(position), apply(velocity), apply(angular_velocity), apply(force), apply(torque), apply(fluid_force);
    apply(radius), apply(density), apply(mass), apply(inv_mass), apply(inv_inertia), apply(id);
    ++permutations;
  }
};

// Moment of inertia of a solid sphere, I = (2/5) m R² (LIGGGHTS fix nve/sphere: INERTIA = 0.4).
inline double sphere_inertia(double mass, double radius) { return 0.4 * mass * radius * radius; }

}  // namespace cohesim
