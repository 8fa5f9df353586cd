#include "app/film/filmed_run.hpp"

#include "app/film/view_set.hpp"
#include "video/optics.hpp"

namespace cohesim::app {

FilmedRun::FilmedRun(render::GlContext& context, render::Renderer& renderer, const FootageCalibration& filming,
                     const FootageCalibration& reading, const Vec3& box)
    : context_(context),
      renderer_(renderer),
      calibration_(reading),
      blur_px_(filming.blur_px),
      camera_(footage_camera(placement_of(filming), box, context.width(), context.height())) {
  look_.tank = false, look_.annotations = false;
  renderer_.draw(render::Scene{box, {}, {}, 0.0, render::ColourMode::uniform, ""}, camera_, look_);
  empty_ = context_.read_frame();
  blur(empty_);
}

void FilmedRun::blur(render::Image& frame) const {
  if (!(blur_px_ > 0)) return;
  video::OpticalModel lens;  // the lens alone: an even backlight, no sensor noise
  lens.gradient = 0, lens.vignette = 0, lens.noise = 0, lens.blur_px = blur_px_;
  video::apply_optics(frame.rgb, frame.width, frame.height, lens, 0);
}

const render::Image& FilmedRun::film(const render::Scene& scene) {
  if (scene.slice) {  // a camera sees the particles, not the liquid's velocity
    render::Scene particles_only = scene;
    particles_only.slice.reset();
    return film(particles_only);
  }
  context_.make_current();  // a caller may draw into another context between two films
  renderer_.draw(scene, camera_, look_);
  frame_ = context_.read_frame();
  blur(frame_);
  return frame_;
}

video::BlobMeasurement FilmedRun::measure(const render::Image& frame) const {
  return video::measure_blob(frame.rgb.data(), frame.width, frame.height, calibration_.scale,
                             calibration_.background == "none" ? nullptr : empty_.rgb.data());
}

}  // namespace cohesim::app
