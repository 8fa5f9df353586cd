#include "video/optics.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace cohesim::video {

void apply_optics(std::vector<uint8_t>& rgb, int width, int height, const OpticalModel& m, int64_t frame) {
  cv::Mat img(height, width, CV_8UC3, rgb.data()), f;
  img.convertTo(f, CV_32FC3);
  // Backlight: 1 − gradient·(½ − x/W) ... brighter on the right, and a quadratic fall-off with the radius.
  const double cx = 0.5 * width, cy = 0.5 * height, r2max = cx * cx + cy * cy;
  for (int y = 0; y < height; ++y) {
    cv::Vec3f* row = f.ptr<cv::Vec3f>(y);
    for (int x = 0; x < width; ++x) {
      const double light = (1.0 - m.gradient * (0.5 - double(x) / width)) *
                           (1.0 - m.vignette * ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r2max);
      row[x] *= float(light);
    }
  }
  if (m.blur_px > 0) cv::GaussianBlur(f, f, cv::Size(0, 0), m.blur_px);
  if (m.noise > 0) {
    cv::Mat n(height, width, CV_32FC3);
    cv::RNG rng(m.seed * 1000003ULL + uint64_t(frame));
    rng.fill(n, cv::RNG::NORMAL, 0.0, m.noise);
    f += n;
  }
  f.convertTo(img, CV_8UC3);  // saturating
}

}  // namespace cohesim::video
