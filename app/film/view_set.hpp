// The views a user asks for (front, top, 3d, slice, camera), drawn off screen side by side: one image a
// video frame, each view also on its own. Shared by `cohesim render` (stored snapshots) and
// `cohesim run --render` (the live state).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"

namespace cohesim {
struct Case;
}

namespace cohesim::app {

// A real camera's placement: position and aim (m, tank coordinates), vertical field of view (degrees).
struct CameraPlacement {
  Vec3 position{0.03, -0.5, 0.1}, target{0.03, 0.03, 0.1};
  double fov_deg = 25.0;
  // A footage calibration (m_per_px > 0): the front and slice views are then the calibrated camera's
  // (render::calibrated_front_camera) instead of the fitted projection.
  double m_per_px = 0.0, surface_row = 0.0;
  double distance_m = 0.0, focal_px = 0.0;  // > 0: the calibrated camera has a lens (perspective)
};

struct FootageCalibration;
// The placement of a clip's camera, from its calibration.
CameraPlacement placement_of(const FootageCalibration& calibration);
// The camera of a clip's calibration (orthographic or perspective) for the tank `box`, at width × height.
render::Camera footage_camera(const CameraPlacement& placement, const Vec3& box, int width, int height);

// "front,top" → the names, each checked (InputError naming an unknown one).
std::vector<std::string> parse_views(const std::string& list);
// "1920x1080" → width and height, both above 0 (InputError otherwise).
std::pair<int, int> parse_size(const std::string& size);
Vec3 parse_point(const std::string& option, const std::string& text);
// --colour uniform|speed|height; --camera-position/--camera-target/--fov (InputError when malformed).
render::ColourMode parse_colour(const std::string& name);
CameraPlacement parse_camera(const std::string& position, const std::string& target, double fov);
// "paper-85C   k = 4000 J/m^3": the case on a frame.
std::string caption_of(const Case& c);

class ViewSet {
 public:
  // Makes the off-screen context (InputError for a size the GL cannot hold).
  ViewSet(std::vector<std::string> views, int width, int height, const CameraPlacement& camera,
          const render::Style& style = {});
  // Draws every view of the scene (the slice, when the scene has one, only in the "slice" view) and
  // calls each(view name, image) per view; returns the views side by side.
  const std::vector<uint8_t>& draw(const render::Scene& scene,
                                   const std::function<void(const std::string&, const render::Image&)>& each = {});
  bool wants_slice() const;
  // The camera a view is drawn through (for a figure's scale bar).
  render::Camera camera(const std::string& view, const Vec3& box) const;
  // One colour range for every frame drawn from now on (render::Style::value_range).
  void set_value_range(const render::Range& range) { style_.value_range = range; }
  int width() const { return width_ * int(views_.size()); }
  int height() const { return height_; }
  const std::vector<std::string>& views() const { return views_; }

 private:
  std::vector<std::string> views_;
  int width_, height_;
  CameraPlacement camera_;
  render::Style style_;
  std::unique_ptr<render::GlContext> context_;
  std::unique_ptr<render::Renderer> renderer_;
  std::vector<uint8_t> composite_;
};

}  // namespace cohesim::app
