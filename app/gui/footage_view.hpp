// The experiment's clip in the desktop app: decoded on demand at any time since the release (seek or read
// on), measured once on load (the same blob metrics as `cohesim measure`, for the plots), and composited
// with a simulated silhouette drawn through the clip's own calibrated camera.
#pragma once

#include <string>

#include "app/film/footage_calibration.hpp"
#include "app/film/footage_series.hpp"
#include "render/gl_context.hpp"
#include "video/footage.hpp"

namespace cohesim::app::gui {

class FootageView {
 public:
  // Opens and measures the clip with its sidecar calibration (InputError when either is unusable).
  explicit FootageView(const std::string& path);
  const std::string& path() const { return path_; }
  const BlobSeries& series() const { return series_; }
  const FootageCalibration& calibration() const { return calibration_; }
  const video::FootageInfo& info() const { return reader_.info(); }
  double first_time() const { return series_.time.front(); }  // s since the release (< 0: the lead-in)
  double last_time() const { return series_.time.back(); }
  // The frame shown at `t` s since the release: the last one at or before t, clamped to the clip.
  int64_t frame_at(double t) const;
  // Decodes frame `index` (the same one again costs nothing; the next one is read on, others seek).
  const video::Frame& frame(int64_t index);
  // The clip's empty tank, the background its blob is segmented against (read once, on first use).
  const std::vector<uint8_t>& empty_tank();

 private:
  std::string path_;
  FootageCalibration calibration_;
  BlobSeries series_;
  video::Footage reader_;
  video::Frame frame_;
  int64_t decoded_ = -1;
  std::vector<uint8_t> empty_tank_;
};

// Columns [x0, x1) of an image.
render::Image crop_columns(const render::Image& image, int x0, int x1);

}  // namespace cohesim::app::gui
