// What the renderer draws: a read-only snapshot of a simulation state, copied out of the engine (or read
// back from a run directory's snapshots), so drawing never touches a running solver.
#pragma once

#include <string>
#include <vector>

#include "engine/vec3.hpp"

namespace cohesim::render {

enum class ColourMode { uniform, speed, height, cohesive_force };

struct ParticleCloud {
  std::vector<Vec3> position;   // m
  std::vector<double> radius;   // m
  std::vector<Vec3> velocity;   // m/s (colour by speed)
  std::vector<double> contact_force;  // N, per particle (colour by cohesive force); may be empty
  size_t size() const { return position.size(); }
};

struct Scene {
  Vec3 box{0.06, 0.06, 0.2};  // the tank, m: [0, box]
  ParticleCloud particles;
  double time = 0.0;          // s
  ColourMode colour = ColourMode::uniform;
};

}  // namespace cohesim::render
