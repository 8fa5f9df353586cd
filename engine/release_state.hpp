// What an effect may change at the release (t = 0, the sampler gone): the particles' velocities and the
// liquid's. Positions are read-only; the packing stays as it was.
#pragma once

#include <vector>

#include "engine/packing.hpp"
#include "engine/vec3.hpp"

namespace cohesim {

class FluidSolver;

class ReleaseState {
 public:
  ReleaseState(const std::vector<Vec3>& position, std::vector<Vec3>& velocity, FluidSolver* liquid,
               const BlobSpec& blob)
      : position(position), velocity(velocity), liquid(liquid), blob(blob) {}
  const std::vector<Vec3>& position;  // storage order
  std::vector<Vec3>& velocity;        // m/s, storage order
  FluidSolver* liquid;                // nullptr without the liquid
  const BlobSpec& blob;               // the sampler the blob was packed in
};

}  // namespace cohesim
