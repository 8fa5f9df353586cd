// Walls: static planes (the tank) and a vertical cylinder (the sampler that holds the blob before release).
// Each wall gives, for a particle centre, the distance to its surface and the unit normal pointing from
// the surface to the centre; a particle of radius R touches it when that distance is below R.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "engine/vec3.hpp"

namespace cohesim {

struct PlaneWall {
  Vec3 point;   // m, a point on the plane
  Vec3 normal;  // unit normal, pointing into the side where particles live
};

struct CylinderWall {                     // axis parallel to z; particles live inside
  double center_x = 0.0, center_y = 0.0;  // m
  double radius = 0.0;                    // m
};

struct Wall {
  std::string name;
  std::variant<PlaneWall, CylinderWall> shape;
};

struct WallGap {
  double distance;  // m, centre to surface (negative if the centre is past the surface)
  Vec3 normal;      // from the surface towards the centre
};

inline WallGap wall_gap(const PlaneWall& w, const Vec3& x) { return {dot(x - w.point, w.normal), w.normal}; }

inline WallGap wall_gap(const CylinderWall& w, const Vec3& x) {
  const double dx = x.x - w.center_x, dy = x.y - w.center_y;
  const double rho = std::sqrt(dx * dx + dy * dy);
  if (rho == 0.0) return {w.radius, {1.0, 0.0, 0.0}};
  return {w.radius - rho, {-dx / rho, -dy / rho, 0.0}};
}

// The six faces of the tank [0, Lx] × [0, Ly] × [0, Lz].
std::vector<Wall> tank_walls(const Vec3& size);

}  // namespace cohesim
