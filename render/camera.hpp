// Cameras for the views of a simulation: where a point of the tank lands on the image.
//
// A camera is a view matrix (world → camera space: x right, y up, looking down −z) and a projection
// (orthographic for the paper's projections, perspective for the 3D orbit and for a virtual camera that
// matches a real one), plus the image size in pixels. Pixel coordinates: origin at the top-left corner
// of the image, x to the right, y down, pixel (i, j) covering [i, i+1) × [j, j+1).
#pragma once

#include <Eigen/Core>

#include "engine/vec3.hpp"

namespace cohesim::render {

struct Camera {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();
  int width = 1, height = 1;
  bool orthographic = true;

  // Pixel coordinates of a world point (x right, y down, from the top-left corner).
  Eigen::Vector2d project(const Vec3& world) const;
  // Pixels per metre at a world point (in orthographic views the same everywhere).
  double pixels_per_metre(const Vec3& world) const;
};

// The front projection: the x–z plane seen along +y (x right, z up), the box [0, L] fitted into the image
// with `margin` (a fraction of the image) on every side, aspect kept.
Camera front_camera(const Vec3& box, int width, int height, double margin = 0.05);
// The top projection: the x–y plane seen from above (x right, y up).
Camera top_camera(const Vec3& box, int width, int height, double margin = 0.05);
// The front projection as a calibrated footage camera sees it: `m_per_px` metres a pixel, the liquid surface
// (z = box.z) on image row `surface_row`, the tank's centre line x = box.x/2 on the image's middle column.
Camera calibrated_front_camera(const Vec3& box, int width, int height, double m_per_px, double surface_row);
// A footage camera with a lens: a pinhole `distance` (m) in front of the tank's mid-plane (y = box.y/2),
// looking along +y, focal length `focal_px` pixels (so distance/focal_px metres a pixel on the mid-plane),
// the surface line of the mid-plane on image row `surface_row`, the tank's centre line on the middle column.
Camera calibrated_perspective_camera(const Vec3& box, int width, int height, double distance, double focal_px,
                                     double surface_row);
// A perspective camera at `eye` looking at `target` (`up` gives the roll), vertical field of view in
// degrees: a real camera's placement, lens and sensor resolution.
Camera look_at_camera(const Vec3& eye, const Vec3& target, const Vec3& up, double fov_y_deg, int width, int height);
// The 3D orbit: around the box centre, azimuth from +x towards +y and elevation above the x–y plane in
// degrees, at `distance` (m), 30° field of view.
Camera orbit_camera(const Vec3& box, double azimuth_deg, double elevation_deg, double distance, int width, int height);

}  // namespace cohesim::render
