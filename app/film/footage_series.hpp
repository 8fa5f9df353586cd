// A clip measured frame by frame (video/blob_metrics.hpp) against its background, with the release time
// found: what `cohesim measure` writes and what `cohesim compare --footage` compares with a run.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "app/film/footage_calibration.hpp"
#include "video/blob_metrics.hpp"
#include "video/footage.hpp"

namespace cohesim::app {

struct BlobSeries {
  std::vector<double> time;  // s since the release
  std::vector<video::BlobMeasurement> blob;
  double fps = 25.0;
  double release = 0.0;  // s into the clip
  // The frames (indices into blob) whose per-pixel median is the background; empty when there is none.
  std::vector<size_t> background_frames;
  // Front depth per frame (NaN where no blob), the paper's s/t over 5 frames and a smoothed velocity.
  std::vector<double> front_depth() const;
  std::vector<double> interval_velocity() const { return video::interval_velocity(front_depth(), fps, 5); }
  std::vector<double> smoothed_velocity() const { return video::smoothed_velocity(front_depth(), fps, 5); }
};

// Measures every frame of the clip (InputError for a file FFmpeg cannot read, a clip cut short or a still
// image, and a calibration that does not fit the clip: check_calibration).
BlobSeries measure_footage(const std::string& path, const FootageCalibration& calibration,
                           video::FootageInfo* info = nullptr);

// The release: the frame before the front first moves down by more than 2 px and keeps moving for the
// next 5 frames (the first frame's time when it never does).
double detect_release(const std::vector<double>& clip_time, const std::vector<double>& depth, double m_per_px);

// The sd of a reading rounded to whole pixels: a uniform error over one pixel, m_per_px/√12.
inline double pixel_rounding(double m_per_px) { return m_per_px / std::sqrt(12.0); }

// The rounding of a clip metric read off a blob of area `area_m2` in whole pixels (the noise's floor):
//  - an edge's row or column (front_depth, rear_depth, width, height): pixel_rounding;
//  - the centroid's depth, an average over the blob: each of its P boundary pixels is counted whole or not,
//    an area error of variance px⁴/12 at a lever z_i − z_c from the centroid, so Var z_c = Σ (z_i − z_c)²
//    px⁴/12 / A²; for a disc of radius R (P = 2πR/px, mean (z_i − z_c)² = R²/2) that is px³/(12πR), i.e.
//    pixel_rounding · √(px / (πR)) with R = √(A/π): a fifth of a pixel's rounding for a 16-px disc;
//  - the area: Var A = P px⁴/12, i.e. pixel_rounding · px · √(2πR/px);
//  - fragments, a count: 1/√12.
// InputError for another metric.
double metric_rounding(const std::string& metric, double m_per_px, double area_m2);

// The reading noise of a per-frame series (NaN where no blob): the sd of the white noise that would give its
// third differences' mean square. Δ³ removes any quadratic trend, and its coefficients 1, −3, 3, −1 give
// Var Δ³ = 20 σ². Taken over every 4 consecutive finite values; never below `floor` (metric_rounding).
double reading_noise(const std::vector<double>& values, double floor);

// The metrics CSV of a series (`cohesim measure`'s format).
std::string series_csv(const BlobSeries& s);
// The width profiles: one row per frame and image row of the blob, time_s,depth_m,width_m.
std::string width_profile_csv(const BlobSeries& s, double m_per_px);

}  // namespace cohesim::app
