// `cohesim measure FOOTAGE`: the blob in every frame of a clip, measured (video/blob_metrics.hpp) into a
// metrics CSV whose columns carry the simulation's names where the quantity is the same.
//   time_s                       since the release (frame time − t0)
//   front_depth_m, rear_depth_m, centroid_depth_m   below the liquid surface
//   front_z_m, front_vz_m_s      the front as height above the tank floor is unknown here: front_z_m is
//                                −front_depth_m (z up, 0 at the surface) and front_vz_m_s its smoothed
//                                derivative (negative falling), as in the simulation's metrics.csv
//   front_interval_velocity_m_s  the paper's v = s/t over 5-frame intervals (positive down)
//   width_m, width_5_95_m, height_m, area_m2, fragments
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "app/commands.hpp"
#include "app/footage_calibration.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "video/blob_metrics.hpp"
#include "video/footage.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {
namespace {

struct MeasureOptions {
  std::string footage, calib, out;
  double mm_per_px = 0, surface_row = -1, release_time = -1;
};

// The per-pixel median of `count` frames spread over [first, last] (a background without the moving blob).
std::vector<uint8_t> median_background(video::Footage& f, int64_t first, int64_t last, int count) {
  std::vector<std::vector<uint8_t>> samples;
  video::Frame fr;
  for (int i = 0; i < count; ++i) {
    const int64_t index = first + (last - first) * i / std::max(1, count - 1);
    if (f.seek(index) && f.next(fr)) samples.push_back(fr.rgb);
  }
  if (samples.empty()) throw InputError("cannot read frames for the background");
  std::vector<uint8_t> bg(samples[0].size());
  std::vector<uint8_t> column(samples.size());
  for (size_t p = 0; p < bg.size(); ++p) {
    for (size_t s = 0; s < samples.size(); ++s) column[s] = samples[s][p];
    std::nth_element(column.begin(), column.begin() + column.size() / 2, column.end());
    bg[p] = column[column.size() / 2];
  }
  return bg;
}

int measure(const MeasureOptions& o) {
  FootageCalibration cal;
  const std::string sidecar = o.calib.empty() ? sidecar_of(o.footage) : o.calib;
  if (!sidecar.empty()) cal = read_calibration(sidecar);
  if (o.mm_per_px > 0) cal.scale.m_per_px = o.mm_per_px * 1e-3;
  if (o.surface_row >= 0) cal.scale.surface_row = o.surface_row;
  if (o.release_time >= 0) cal.release_time = o.release_time;
  if (sidecar.empty() && (o.mm_per_px <= 0 || o.surface_row < 0))
    throw InputError("no calibration for " + o.footage + ": give --calib FILE, a sidecar " +
                     fs::path(o.footage).replace_extension(".calib.toml").string() + ", or --mm-per-px and --surface-row");
  std::unique_ptr<video::Footage> f;
  try {
    f = std::make_unique<video::Footage>(o.footage);
  } catch (const video::FootageError& e) {
    throw InputError(e.what());
  }
  const auto info = f->info();
  const int64_t frames = std::max<int64_t>(info.frames, 1);
  const int64_t pre = cal.release_time > 0 ? std::llround(cal.release_time * info.fps) : 0;
  const std::vector<uint8_t> background =
      cal.background == "pre_release" && pre >= 1 ? median_background(*f, 0, pre - 1, int(std::min<int64_t>(pre, 9)))
                                                  : median_background(*f, 0, frames - 1, 15);
  f->seek(0);
  std::vector<video::BlobMeasurement> m;
  std::vector<double> t;
  video::Frame fr;
  while (f->next(fr)) {
    m.push_back(video::measure_blob(fr.rgb.data(), fr.width, fr.height, cal.scale, background.data()));
    t.push_back(fr.time);
  }
  if (m.empty()) throw InputError(o.footage + ": no frames");
  std::vector<double> depth;
  for (const auto& x : m) depth.push_back(x.found ? x.front_depth_m : std::nan(""));
  // The release: given, or the onset of motion — the first frame after which the front has moved down by
  // more than 2 px and keeps moving for the next 5 frames.
  double t0 = cal.release_time;
  if (t0 < 0) {
    t0 = t.front();
    const double step = 2 * cal.scale.m_per_px;
    for (size_t i = 0; i + 5 < depth.size(); ++i) {
      bool moving = std::isfinite(depth[i]);
      for (size_t j = i + 1; j <= i + 5 && moving; ++j) moving = std::isfinite(depth[j]) && depth[j] > depth[i] + step * double(j - i) / 5;
      if (moving) {
        t0 = t[i > 0 ? i - 1 : 0];
        break;
      }
    }
  }
  const std::vector<double> interval = video::interval_velocity(depth, info.fps, 5), smooth = video::smoothed_velocity(depth, info.fps, 5);
  std::ostringstream csv;
  csv.precision(7);
  csv << "time_s,front_depth_m,rear_depth_m,centroid_depth_m,front_z_m,front_vz_m_s,front_interval_velocity_m_s,"
         "width_m,width_5_95_m,height_m,area_m2,fragments\n";
  for (size_t i = 0; i < m.size(); ++i) {
    const auto& x = m[i];
    auto num = [](double v) { return std::isfinite(v) ? std::to_string(v) : std::string(); };
    csv << t[i] - t0 << "," << num(x.found ? x.front_depth_m : NAN) << "," << num(x.found ? x.rear_depth_m : NAN) << ","
        << num(x.found ? x.centroid_depth_m : NAN) << "," << num(x.found ? -x.front_depth_m : NAN) << ","
        << num(-smooth[i]) << "," << num(interval[i]) << "," << num(x.found ? x.width_m : NAN) << ","
        << num(x.found ? x.width_5_95_m : NAN) << "," << num(x.found ? x.height_m : NAN) << ","
        << num(x.found ? x.area_m2 : NAN) << "," << x.fragments << "\n";
  }
  const std::string out = o.out.empty() ? fs::path(o.footage).replace_extension(".metrics.csv").string() : o.out;
  write_file_atomically(out, csv.str());
  std::printf("%s: %zu frames, release at %.3f s, %s\n", o.footage.c_str(), m.size(), t0, out.c_str());
  return 0;
}

}  // namespace

Command add_measure_command(CLI::App& app) {
  auto* sub = app.add_subcommand("measure", "Measure the blob in every frame of a clip (front, widths, area, fragments)");
  auto o = std::make_shared<MeasureOptions>();
  sub->add_option("footage", o->footage, "The clip (.mp4, .mov, .avi, ...)")->required();
  sub->add_option("--calib", o->calib, "Calibration TOML (default: the clip's sidecar <clip>.calib.toml)");
  sub->add_option("--mm-per-px", o->mm_per_px, "Scale, mm per pixel (overrides the calibration)");
  sub->add_option("--surface-row", o->surface_row, "Image row of the liquid surface (overrides the calibration)");
  sub->add_option("--release-time", o->release_time, "Release time in the clip, s (default: detected)");
  sub->add_option("--out", o->out, "Metrics CSV (default: <clip>.metrics.csv)");
  return [o] { return measure(*o); };
}

}  // namespace cohesim::app
