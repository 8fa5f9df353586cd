#include "engine/walls.hpp"

namespace cohesim {

std::vector<Wall> tank_walls(const Vec3& size) {
  return {
      {"tank_x0", PlaneWall{{0, 0, 0}, {1, 0, 0}}},    {"tank_x1", PlaneWall{{size.x, 0, 0}, {-1, 0, 0}}},
      {"tank_y0", PlaneWall{{0, 0, 0}, {0, 1, 0}}},    {"tank_y1", PlaneWall{{0, size.y, 0}, {0, -1, 0}}},
      {"tank_floor", PlaneWall{{0, 0, 0}, {0, 0, 1}}}, {"tank_top", PlaneWall{{0, 0, size.z}, {0, 0, -1}}},
  };
}

}  // namespace cohesim
