// What the renderer draws: a read-only snapshot of a simulation state, copied out of the engine (or read
// back from a run directory's snapshots), so drawing never touches a running solver.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/vec3.hpp"

namespace cohesim::render {

enum class ColourMode { uniform, speed, height, cluster, cohesive_force };

struct ParticleCloud {
  std::vector<Vec3> position;          // m
  std::vector<double> radius;          // m
  std::vector<Vec3> velocity;          // m/s (colour by speed)
  std::vector<double> cohesive_force;  // N, summed over each particle's contacts (colour by it); may be empty
  size_t size() const { return position.size(); }
};

// The liquid on a vertical x–z plane (the paper's Fig. 9: the central section y = L_y/2): the cell-centred
// velocity of nx × nz cells of dx × dz from the corner `origin`, x fastest.
struct LiquidSlice {
  Vec3 origin;
  double dx = 0.0, dz = 0.0;
  int nx = 0, nz = 0;
  std::vector<Vec3> velocity;  // m/s
  const Vec3& at(int i, int k) const { return velocity[size_t(k) * size_t(nx) + size_t(i)]; }
};

struct Scene {
  Vec3 box{0.06, 0.06, 0.2};  // the tank, m: [0, box]
  ParticleCloud particles;
  std::optional<LiquidSlice> slice;
  double time = 0.0;  // s
  ColourMode colour = ColourMode::uniform;
  std::string caption;  // e.g. "85 °C, k = 4000 J/m³"; the time is added
};

}  // namespace cohesim::render
