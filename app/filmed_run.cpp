#include "app/filmed_run.hpp"

#include "app/view_set.hpp"

namespace cohesim::app {

FilmedRun::FilmedRun(render::GlContext& context, render::Renderer& renderer, const FootageCalibration& filming, const FootageCalibration& reading,
                     const Vec3& box)
    : context_(context),
      renderer_(renderer),
      calibration_(reading),
      camera_(footage_camera(placement_of(filming), box, context.width(), context.height())) {
  look_.tank = false, look_.annotations = false;
  renderer_.draw(render::Scene{box, {}, {}, 0.0, render::ColourMode::uniform, ""}, camera_, look_);
  empty_ = context_.read_frame();
}

const render::Image& FilmedRun::film(const render::Scene& scene) {
  if (scene.slice) {  // a camera sees the particles, not the liquid's velocity
    render::Scene particles_only = scene;
    particles_only.slice.reset();
    return film(particles_only);
  }
  renderer_.draw(scene, camera_, look_);
  frame_ = context_.read_frame();
  return frame_;
}

video::BlobMeasurement FilmedRun::measure(const render::Image& frame) const {
  return video::measure_blob(frame.rgb.data(), frame.width, frame.height, calibration_.scale,
                             calibration_.background == "none" ? nullptr : empty_.rgb.data());
}

}  // namespace cohesim::app
