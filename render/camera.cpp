#include "render/camera.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace cohesim::render {
namespace {

Eigen::Vector3d v3(const Vec3& a) { return {a.x, a.y, a.z}; }

// World → camera: rows are the camera's right, up and backward axes.
Eigen::Matrix4d view_matrix(const Eigen::Vector3d& eye, const Eigen::Vector3d& right, const Eigen::Vector3d& up,
                            const Eigen::Vector3d& back) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = right.transpose();
  m.block<1, 3>(1, 0) = up.transpose();
  m.block<1, 3>(2, 0) = back.transpose();
  m(0, 3) = -right.dot(eye), m(1, 3) = -up.dot(eye), m(2, 3) = -back.dot(eye);
  return m;
}

// glOrtho: camera-space [l, r] × [b, t] × [−n, −f] → the unit cube.
Eigen::Matrix4d ortho(double l, double r, double b, double t, double n, double f) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = 2 / (r - l), m(1, 1) = 2 / (t - b), m(2, 2) = -2 / (f - n);
  m(0, 3) = -(r + l) / (r - l), m(1, 3) = -(t + b) / (t - b), m(2, 3) = -(f + n) / (f - n), m(3, 3) = 1;
  return m;
}

// gluPerspective.
Eigen::Matrix4d perspective(double fov_y_deg, double aspect, double n, double f) {
  const double c = 1.0 / std::tan(0.5 * fov_y_deg * std::numbers::pi / 180.0);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = c / aspect, m(1, 1) = c, m(2, 2) = (f + n) / (n - f), m(2, 3) = 2 * f * n / (n - f), m(3, 2) = -1;
  return m;
}

// An orthographic camera showing the rectangle [0, a] × [0, b] of its own (right, up) plane, fitted.
Camera fitted_ortho(const Eigen::Matrix4d& view, double a, double b, double depth, int w, int h, double margin) {
  Camera c;
  c.view = view, c.width = w, c.height = h, c.orthographic = true;
  // Metres per pixel: the larger of what fits each way inside the margins.
  const double s = std::max(a / (w * (1 - 2 * margin)), b / (h * (1 - 2 * margin)));
  const double half_w = 0.5 * w * s, half_h = 0.5 * h * s;
  c.projection = ortho(0.5 * a - half_w, 0.5 * a + half_w, 0.5 * b - half_h, 0.5 * b + half_h, -depth, 2 * depth);
  return c;
}

}  // namespace

Eigen::Vector2d Camera::project(const Vec3& world) const {
  const Eigen::Vector4d clip = projection * view * Eigen::Vector4d(world.x, world.y, world.z, 1.0);
  const double nx = clip.x() / clip.w(), ny = clip.y() / clip.w();
  return {0.5 * (nx + 1.0) * width, 0.5 * (1.0 - ny) * height};
}

double Camera::pixels_per_metre(const Vec3& world) const {
  const Eigen::Vector4d c = view * Eigen::Vector4d(world.x, world.y, world.z, 1.0);
  // A displacement of 1 m along the camera's right axis at that depth.
  const Eigen::Vector4d a = projection * c, b = projection * (c + Eigen::Vector4d(1e-3, 0, 0, 0));
  return std::fabs(b.x() / b.w() - a.x() / a.w()) * 0.5 * width / 1e-3;
}

Camera front_camera(const Vec3& box, int width, int height, double margin) {
  // Looking along +y from y = 0: right = +x, up = +z, backward = −y.
  const Eigen::Matrix4d v = view_matrix({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, -1, 0});
  return fitted_ortho(v, box.x, box.z, std::max({box.x, box.y, box.z}), width, height, margin);
}

Camera top_camera(const Vec3& box, int width, int height, double margin) {
  // Looking down −z from above: right = +x, up = +y, backward = +z.
  const Eigen::Matrix4d v = view_matrix({0, 0, box.z}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  return fitted_ortho(v, box.x, box.y, std::max({box.x, box.y, box.z}), width, height, margin);
}

Camera calibrated_front_camera(const Vec3& box, int width, int height, double m_per_px, double surface_row) {
  Camera c;
  c.view = view_matrix({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, -1, 0});  // camera x = world x, camera y = world z
  c.width = width, c.height = height, c.orthographic = true;
  const double half_w = 0.5 * width * m_per_px;
  const double top = box.z + surface_row * m_per_px, bottom = top - height * m_per_px;  // row 0 is the top edge
  const double depth = std::max({box.x, box.y, box.z});
  c.projection = ortho(0.5 * box.x - half_w, 0.5 * box.x + half_w, bottom, top, -depth, 2 * depth);
  return c;
}

Camera calibrated_perspective_camera(const Vec3& box, int width, int height, double distance, double focal_px,
                                     double surface_row) {
  const double s = distance / focal_px;                           // m a pixel on the mid-plane
  const double z_mid = box.z - (0.5 * height - surface_row) * s;  // the middle row's height there
  const double fov = 2.0 * std::atan(0.5 * height / focal_px) * 180.0 / std::numbers::pi;
  return look_at_camera({0.5 * box.x, 0.5 * box.y - distance, z_mid}, {0.5 * box.x, 0.5 * box.y, z_mid}, {0, 0, 1}, fov,
                        width, height);
}

Camera look_at_camera(const Vec3& eye, const Vec3& target, const Vec3& up, double fov_y_deg, int width, int height) {
  const Eigen::Vector3d e = v3(eye), back = (e - v3(target)).normalized();
  const Eigen::Vector3d right = v3(up).cross(back).normalized(), true_up = back.cross(right);
  Camera c;
  c.view = view_matrix(e, right, true_up, back);
  const double dist = (e - v3(target)).norm();
  c.projection = perspective(fov_y_deg, double(width) / height, std::max(1e-4, 0.01 * dist), 100 * dist);
  c.width = width, c.height = height, c.orthographic = false;
  return c;
}

Camera orbit_camera(const Vec3& box, double azimuth_deg, double elevation_deg, double distance, int width, int height) {
  const double a = azimuth_deg * std::numbers::pi / 180, el = elevation_deg * std::numbers::pi / 180;
  const Vec3 centre = box * 0.5;
  const Vec3 eye = centre + Vec3{std::cos(el) * std::cos(a), std::cos(el) * std::sin(a), std::sin(el)} * distance;
  return look_at_camera(eye, centre, {0, 0, 1}, 30.0, width, height);
}

}  // namespace cohesim::render
