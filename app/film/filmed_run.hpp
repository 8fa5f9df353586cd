// A run as the experiment's camera films it: a state drawn through the camera of a clip's calibration
// (orthographic or perspective), at the clip's size, in the backlit look (dark particles on white, no tank,
// no captions), blurred by the lens as the calibration's blur_px says (a blurred edge and a lone particle
// cross the threshold elsewhere than sharp ones: a pixel of width at 1 px), and measured by the same
// blob-metric code as the clip, against the empty tank drawn the same way as its background. `compare
// --footage` and `calibrate --against CLIP` both set runs against clips this way, so that simulation and
// experiment are read in one metric space.
#pragma once

#include "app/film/footage_calibration.hpp"
#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include "render/scene.hpp"
#include "video/blob_metrics.hpp"

namespace cohesim::app {

class FilmedRun {
 public:
  // `context` is current and of the clip's size; `renderer` draws into it.
  FilmedRun(render::GlContext& context, render::Renderer& renderer, const FootageCalibration& calibration,
            const Vec3& box)
      : FilmedRun(context, renderer, calibration, calibration, box) {}
  // Filmed through one camera, read with another calibration (measurement_model.hpp: a camera that is not
  // the one its calibration claims, a reading with its own threshold).
  FilmedRun(render::GlContext& context, render::Renderer& renderer, const FootageCalibration& filming,
            const FootageCalibration& reading, const Vec3& box);
  // The frame the camera would record of this state.
  const render::Image& film(const render::Scene& scene);
  // The clip's metrics of a filmed frame.
  video::BlobMeasurement measure(const render::Image& frame) const;
  const render::Camera& camera() const { return camera_; }
  // The empty tank filmed the same way: the background the frames are measured against.
  const render::Image& empty() const { return empty_; }

 private:
  void blur(render::Image& frame) const;
  render::GlContext& context_;
  render::Renderer& renderer_;
  FootageCalibration calibration_;
  double blur_px_ = 0;  // the filming camera's
  render::Camera camera_;
  render::Style look_;
  render::Image empty_, frame_;
};

}  // namespace cohesim::app
