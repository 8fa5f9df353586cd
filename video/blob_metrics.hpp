// The blob in one image: segmented from the background and measured, the same code for footage and for
// rendered simulation frames. Image coordinates: pixel (x, y) covers [x, x+1) × [y, y+1), y down; depths
// are below the liquid surface row, in metres through the scale (orthographic camera).
//
// Segmentation: the grey level's difference from a background image when there is one (frames before the
// release, or the clip's median), else the grey level itself; a threshold by Otsu's method (or a set one);
// polarity picked so that the blob is the minority of the region; an opening against sensor noise;
// connected components of at least `min_fragment_px` pixels are the blob and its fragments. The outer edges
// (front, rear, width, height) are read to a fraction of a pixel, where the signal crosses the threshold.
#pragma once

#include <cstdint>
#include <vector>

namespace cohesim::video {

enum class Polarity { detect, dark_on_bright, bright_on_dark };

struct ImageScale {
  double m_per_px = 1e-4;                          // metres per pixel
  double surface_row = 0;                          // image row (may be fractional) of the liquid surface
  int roi_x = 0, roi_y = 0, roi_w = 0, roi_h = 0;  // region of interest (0 width: the whole image)
  Polarity polarity = Polarity::detect;
  double threshold = 0;         // grey levels (0: Otsu)
  double threshold_offset = 0;  // grey levels added to the threshold (set or Otsu's): a biased reading
  int min_fragment_px = 6;      // smaller components are noise
  int open_px = 3;              // side of the opening against sensor noise (0: none; a lone particle narrower
                                // than this is removed with the noise)
};

struct BlobMeasurement {
  bool found = false;
  double front_depth_m = 0, rear_depth_m = 0, centroid_depth_m = 0, centroid_x_m = 0;
  double width_m = 0, width_5_95_m = 0, height_m = 0, area_m2 = 0;
  int fragments = 0;
  std::vector<double> width_profile_m;  // per image row from the rear to the front: extent of the blob
  // Whole pixels between the blob's outermost pixels and the region's edges: 0 where the blob touches an edge,
  // and the extent across it is cut there (a blob leaving the frame).
  int clear_top_px = 0, clear_bottom_px = 0, clear_left_px = 0, clear_right_px = 0;
  Polarity polarity = Polarity::detect;  // as found
};

// rgb: width × height × 3, rows top to bottom; background: an RGB image of the same size, or null.
BlobMeasurement measure_blob(const uint8_t* rgb, int width, int height, const ImageScale& scale,
                             const uint8_t* background = nullptr);

// The front velocity as the paper reads it: v = s/t over intervals of `frames` frames (5 at 25 fps = 0.2 s),
// positive downward, at the interval's end; and a smoothed instantaneous one (central differences of a
// moving average of `window` frames). Both NaN where they are undefined.
std::vector<double> interval_velocity(const std::vector<double>& depth, double fps, int frames = 5);
std::vector<double> smoothed_velocity(const std::vector<double>& depth, double fps, int window = 5);

}  // namespace cohesim::video
