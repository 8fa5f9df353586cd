#include "app/film/measurement_model.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace cohesim::app {

FootageCalibration filming_camera(const FootageCalibration& claimed, const Measurement& m) {
  FootageCalibration cam = claimed;
  cam.scale.m_per_px = claimed.scale.m_per_px / m.scale;
  if (m.inverse_distance > 0.0) {
    // Behind an orthographic claim: the mid-plane keeps the true scale, nearer points are magnified.
    cam.perspective = true;
    cam.distance_m = 1.0 / m.inverse_distance;
    cam.focal_px = cam.distance_m / cam.scale.m_per_px;
  } else if (claimed.perspective) {
    cam.focal_px = claimed.distance_m / cam.scale.m_per_px;
  }
  return cam;
}

FootageCalibration reading_calibration(const FootageCalibration& claimed, const Measurement& m) {
  FootageCalibration cal = claimed;
  cal.scale.threshold_offset += m.threshold_bias;
  return cal;
}

std::vector<double> frame_state_times(int frames, int lead, double fps, const Measurement& m) {
  std::vector<double> t(size_t(std::max(frames, 0)), 0.0);
  std::mt19937_64 rng(m.seed * 0x9e3779b97f4a7c15ull + 17);
  std::normal_distribution<double> jitter(0.0, 1.0);
  const double limit = 0.45 / fps;
  for (int f = 0; f < frames; ++f) {
    const double e = m.frame_jitter > 0.0 ? std::clamp(m.frame_jitter * jitter(rng), -limit, limit) : 0.0;
    t[size_t(f)] = f < lead ? 0.0 : std::max(0.0, (f - lead) / fps + e);
  }
  return t;
}

namespace {

// Front depth at time t, linear between the frames that found the blob; the first one before them.
double depth_at(const std::vector<double>& time, const std::vector<double>& depth, double t) {
  double t0 = NAN, d0 = NAN;
  for (size_t i = 0; i < time.size(); ++i) {
    if (!std::isfinite(depth[i])) continue;
    if (time[i] >= t) {
      if (!std::isfinite(t0) || time[i] == t) return depth[i];
      return d0 + (depth[i] - d0) * (t - t0) / (time[i] - t0);
    }
    t0 = time[i], d0 = depth[i];
  }
  return d0;  // after the last frame: the last depth (NaN when none)
}

}  // namespace

VelocityTable read_front_velocity(const BlobSeries& series, const std::vector<double>& times, const Measurement& m) {
  const std::vector<double> depth = series.front_depth();
  VelocityTable table;
  table.quantity = "front_interval";
  for (size_t i = 0; i < times.size(); ++i) {
    const double t = times[i];
    const double from = m.velocity_window > 0.0 ? std::max(0.0, t - m.velocity_window) : (i ? times[i - 1] : 0.0);
    table.time.push_back(t);
    table.velocity.push_back((depth_at(series.time, depth, t) - depth_at(series.time, depth, from)) / (t - from));
  }
  return table;
}

}  // namespace cohesim::app
