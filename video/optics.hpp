// An experiment-like optical model for synthetic footage: what a camera behind a glass tank on a
// backlight adds to a clean frame. In order: an uneven backlight (a linear gradient across the frame and a
// radial fall-off towards the corners, multiplying the image), lens blur (Gaussian), sensor noise
// (Gaussian, seeded per frame); the compression comes from the H.264 writer.
#pragma once

#include <cstdint>
#include <vector>

namespace cohesim::video {

struct OpticalModel {
  double gradient = 0.15;  // relative brightness change from the left edge to the right
  double vignette = 0.20;  // relative darkening in the corners
  double blur_px = 1.0;    // Gaussian σ, pixels (0: none)
  double noise = 4.0;      // σ of the sensor noise, grey levels
  uint64_t seed = 1;
};

// Applies the model to an RGB frame in place; `frame` seeds the noise (the same frame, the same noise).
void apply_optics(std::vector<uint8_t>& rgb, int width, int height, const OpticalModel& model, int64_t frame);

}  // namespace cohesim::video
