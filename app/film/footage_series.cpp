#include "app/film/footage_series.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>

#include "engine/errors.hpp"

namespace cohesim::app {
namespace {

// The per-pixel median of `count` frames spread over [first, last] (a background without the moving blob);
// the frames it took in `taken`.
std::vector<uint8_t> median_background(video::Footage& f, const std::string& path, int64_t first, int64_t last,
                                       int count, std::vector<size_t>& taken) {
  std::vector<std::vector<uint8_t>> samples;
  video::Frame fr;
  for (int i = 0; i < count; ++i) {
    const int64_t index = first + (last - first) * i / std::max(1, count - 1);
    if (f.seek(index) && f.next(fr)) samples.push_back(fr.rgb), taken.push_back(size_t(index));
  }
  if (samples.empty())
    throw InputError(path + ": cannot read frames " + std::to_string(first) + " to " + std::to_string(last) +
                     " for the background");
  std::vector<uint8_t> bg(samples[0].size()), column(samples.size());
  for (size_t p = 0; p < bg.size(); ++p) {
    for (size_t s = 0; s < samples.size(); ++s) column[s] = samples[s][p];
    std::nth_element(column.begin(), column.begin() + column.size() / 2, column.end());
    bg[p] = column[column.size() / 2];
  }
  return bg;
}

}  // namespace

std::vector<double> BlobSeries::front_depth() const {
  std::vector<double> d;
  for (const auto& b : blob) d.push_back(b.found ? b.front_depth_m : std::nan(""));
  return d;
}

double detect_release(const std::vector<double>& t, const std::vector<double>& depth, double m_per_px) {
  const double step = 2 * m_per_px;
  for (size_t i = 0; i + 5 < depth.size(); ++i) {
    bool moving = std::isfinite(depth[i]);
    for (size_t j = i + 1; j <= i + 5 && moving; ++j)
      moving = std::isfinite(depth[j]) && depth[j] > depth[i] + step * double(j - i) / 5;
    if (moving) return t[i];  // the last frame at rest
  }
  return t.empty() ? 0.0 : t.front();
}

namespace {

BlobSeries measure_clip(const std::string& path, const FootageCalibration& cal, video::FootageInfo* info_out) {
  auto f = std::make_unique<video::Footage>(path);
  const auto info = f->info();
  check_calibration(cal, info, path);
  if (info_out) *info_out = info;
  const int64_t frames = std::max<int64_t>(info.frames, 1);
  BlobSeries s;
  s.fps = info.fps;
  std::vector<double> clip_time;
  // Every frame measured against the background of the frames before `release_frame` ("pre_release") or
  // from it on ("median"): the resting blob is the one thing that stays put, and would be in the median of a
  // short clip (every frame is taken when there are at most 15).
  auto measure_all = [&](int64_t release_frame) {
    s.blob.clear(), s.background_frames.clear(), clip_time.clear();
    const int64_t first = release_frame < frames - 1 ? release_frame : 0;
    const std::vector<uint8_t> background =
        cal.background == "none" ? std::vector<uint8_t>()
        : cal.background == "pre_release" && release_frame >= 1
            ? median_background(*f, path, 0, release_frame - 1, int(std::min<int64_t>(release_frame, 9)),
                                s.background_frames)
            : median_background(*f, path, first, frames - 1, int(std::min<int64_t>(frames - first, 15)),
                                s.background_frames);
    f->seek(0);
    video::Frame fr;
    while (f->next(fr)) {
      s.blob.push_back(video::measure_blob(fr.rgb.data(), fr.width, fr.height, cal.scale,
                                           background.empty() ? nullptr : background.data()));
      clip_time.push_back(fr.time);
    }
    if (s.blob.empty()) throw InputError(path + ": no frames");
  };
  if (cal.release_time >= 0) {
    measure_all(cal.release_time > 0 ? std::llround(cal.release_time * info.fps) : 0);
    s.release = cal.release_time;
  } else {
    // A release to be found: found first against every frame's median, then the clip measured again against
    // the median from it on, and the release found again on that cleaner reading.
    measure_all(0);
    s.release = detect_release(clip_time, s.front_depth(), cal.scale.m_per_px);
    const auto at = std::lower_bound(clip_time.begin(), clip_time.end(), s.release - 0.5 / info.fps);
    if (cal.background == "median" && at != clip_time.begin() && at != clip_time.end()) {
      measure_all(at - clip_time.begin());
      s.release = detect_release(clip_time, s.front_depth(), cal.scale.m_per_px);
    }
  }
  for (double t : clip_time) s.time.push_back(t - s.release);
  return s;
}

}  // namespace

BlobSeries measure_footage(const std::string& path, const FootageCalibration& cal, video::FootageInfo* info_out) {
  // A clip that cannot be read to its end (video/footage.hpp) is bad input, wherever the reading stops.
  try {
    return measure_clip(path, cal, info_out);
  } catch (const video::FootageError& e) {
    throw InputError(e.what());
  }
}

double metric_rounding(const std::string& metric, double px, double area_m2) {
  if (metric == "front_depth" || metric == "rear_depth" || metric == "width" || metric == "height")
    return pixel_rounding(px);
  const double radius = std::sqrt(std::max(area_m2, px * px) / std::numbers::pi);  // at least a pixel
  if (metric == "centroid_depth") return pixel_rounding(px) * std::sqrt(px / (std::numbers::pi * radius));
  if (metric == "area") return pixel_rounding(px) * px * std::sqrt(2 * std::numbers::pi * radius / px);
  if (metric == "fragments") return 1 / std::sqrt(12.0);
  throw InputError("no clip metric '" + metric + "'");
}

double reading_noise(const std::vector<double>& v, double floor) {
  double sum = 0;
  size_t n = 0;
  for (size_t i = 0; i + 3 < v.size(); ++i) {
    const double d3 = v[i + 3] - 3 * v[i + 2] + 3 * v[i + 1] - v[i];
    if (std::isfinite(d3)) sum += d3 * d3, ++n;
  }
  return n ? std::max(floor, std::sqrt(sum / double(n) / 20)) : floor;
}

std::string series_csv(const BlobSeries& s) {
  const std::vector<double> interval = s.interval_velocity(), smooth = s.smoothed_velocity();
  std::ostringstream csv;
  csv << "time_s,front_depth_m,rear_depth_m,centroid_depth_m,front_z_m,front_vz_m_s,front_interval_velocity_m_s,"
         "width_m,width_5_95_m,height_m,area_m2,fragments\n";
  auto num = [](double v) { return std::isfinite(v) ? std::to_string(v) : std::string(); };
  for (size_t i = 0; i < s.blob.size(); ++i) {
    const auto& x = s.blob[i];
    const double nan = std::nan("");
    csv << s.time[i] << "," << num(x.found ? x.front_depth_m : nan) << "," << num(x.found ? x.rear_depth_m : nan) << ","
        << num(x.found ? x.centroid_depth_m : nan) << "," << num(x.found ? -x.front_depth_m : nan) << ","
        << num(-smooth[i]) << "," << num(interval[i]) << "," << num(x.found ? x.width_m : nan) << ","
        << num(x.found ? x.width_5_95_m : nan) << "," << num(x.found ? x.height_m : nan) << ","
        << num(x.found ? x.area_m2 : nan) << "," << x.fragments << "\n";
  }
  return csv.str();
}

std::string width_profile_csv(const BlobSeries& s, double m_per_px) {
  std::ostringstream csv;
  csv << "time_s,depth_m,width_m\n";
  for (size_t i = 0; i < s.blob.size(); ++i) {
    const auto& b = s.blob[i];
    if (!b.found) continue;
    for (size_t r = 0; r < b.width_profile_m.size(); ++r)  // rows from the rear down to the front
      csv << s.time[i] << "," << b.rear_depth_m + (double(r) + 0.5) * m_per_px << "," << b.width_profile_m[r] << "\n";
  }
  return csv.str();
}

}  // namespace cohesim::app
