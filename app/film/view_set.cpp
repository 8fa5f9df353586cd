#include "app/film/view_set.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "app/film/footage_calibration.hpp"
#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/text_fields.hpp"

namespace cohesim::app {
namespace {

const char* kViews[] = {"front", "top", "3d", "slice", "camera"};

render::Camera camera_for(const std::string& view, const Vec3& box, int w, int h, const CameraPlacement& cam) {
  if ((view == "front" || view == "slice") && cam.m_per_px > 0) return footage_camera(cam, box, w, h);
  if (view == "front" || view == "slice") return render::front_camera(box, w, h);
  if (view == "top") return render::top_camera(box, w, h);
  if (view == "camera") return render::look_at_camera(cam.position, cam.target, {0, 0, 1}, cam.fov_deg, w, h);
  // 3d: the whole tank in a 30° field of view, from −60° azimuth and 20° elevation.
  return render::orbit_camera(box, -60.0, 20.0, 2.2 * std::max({box.x, box.y, box.z}), w, h);
}

}  // namespace

CameraPlacement placement_of(const FootageCalibration& cal) {
  CameraPlacement p;
  p.m_per_px = cal.scale.m_per_px, p.surface_row = cal.scale.surface_row;
  if (cal.perspective) p.distance_m = cal.distance_m, p.focal_px = cal.focal_px;
  return p;
}

render::Camera footage_camera(const CameraPlacement& p, const Vec3& box, int w, int h) {
  if (p.distance_m > 0 && p.focal_px > 0)
    return render::calibrated_perspective_camera(box, w, h, p.distance_m, p.focal_px, p.surface_row);
  return render::calibrated_front_camera(box, w, h, p.m_per_px, p.surface_row);
}

std::vector<std::string> parse_views(const std::string& list) {
  std::vector<std::string> views;
  for (const std::string& v : split_list(list)) {
    if (std::find(std::begin(kViews), std::end(kViews), v) == std::end(kViews))
      throw InputError("unknown view '" + v + "' (front, top, 3d, slice, camera)");
    views.push_back(v);
  }
  if (views.empty()) throw InputError("no view named (front, top, 3d, slice, camera)");
  return views;
}

std::pair<int, int> parse_size(const std::string& size) {
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(size.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w <= 0 || h <= 0)
    throw InputError("--size " + size + " is not WIDTHxHEIGHT with both above 0");
  return {w, h};
}

Vec3 parse_point(const std::string& option, const std::string& text) {
  Vec3 p;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &p.x, &p.y, &p.z, &tail) != 3)
    throw InputError(option + " " + text + " is not x,y,z (m)");
  return p;
}

namespace {
const std::map<std::string, render::ColourMode>& colour_modes() {
  static const std::map<std::string, render::ColourMode> m = {{"uniform", render::ColourMode::uniform},
                                                              {"speed", render::ColourMode::speed},
                                                              {"height", render::ColourMode::height},
                                                              {"cluster", render::ColourMode::cluster},
                                                              {"cohesive_force", render::ColourMode::cohesive_force}};
  return m;
}

}  // namespace

render::ColourMode parse_colour(const std::string& name) {
  const auto it = colour_modes().find(name);
  if (it == colour_modes().end())
    throw InputError("unknown colour mode '" + name + "' (uniform, speed, height, cluster, cohesive_force)");
  return it->second;
}

CameraPlacement parse_camera(const std::string& position, const std::string& target, double fov) {
  CameraPlacement c;
  if (!position.empty()) c.position = parse_point("--camera-position", position);
  if (!target.empty()) c.target = parse_point("--camera-target", target);
  if (!(fov > 0 && fov < 170)) throw InputError("--fov must be in (0, 170) degrees");
  c.fov_deg = fov;
  return c;
}

std::string caption_of(const Case& c) {
  char caption[128];
  std::snprintf(caption, sizeof caption, "%s   k = %g J/m^3", c.name.c_str(), c.cohesion.k);
  return caption;
}

ViewSet::ViewSet(std::vector<std::string> views, int width, int height, const CameraPlacement& camera,
                 const render::Style& style)
    : views_(std::move(views)), width_(width), height_(height), camera_(camera), style_(style) {
  try {
    context_ = render::make_offscreen_context(width, height);
  } catch (const render::RenderError& e) {
    throw InputError(e.what());
  }
  renderer_ = std::make_unique<render::Renderer>();
  composite_.resize(size_t(this->width()) * size_t(height) * 3);
}

render::Camera ViewSet::camera(const std::string& view, const Vec3& box) const {
  return camera_for(view, box, width_, height_, camera_);
}

bool ViewSet::wants_slice() const { return std::find(views_.begin(), views_.end(), "slice") != views_.end(); }

const std::vector<uint8_t>& ViewSet::draw(const render::Scene& scene,
                                          const std::function<void(const std::string&, const render::Image&)>& each) {
  context_->make_current();  // a figure may have drawn into its own context since
  render::Scene s = scene;
  const size_t row = size_t(width_) * 3, wide = row * views_.size();
  for (size_t v = 0; v < views_.size(); ++v) {
    s.slice = views_[v] == "slice" ? scene.slice : std::nullopt;
    renderer_->draw(s, camera_for(views_[v], scene.box, width_, height_, camera_), style_);
    const render::Image img = context_->read_frame();
    if (each) each(views_[v], img);
    for (int y = 0; y < height_; ++y)
      std::copy_n(&img.rgb[size_t(y) * row], row, &composite_[size_t(y) * wide + v * row]);
  }
  return composite_;
}

}  // namespace cohesim::app
