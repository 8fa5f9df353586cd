// `cohesim measure FOOTAGE`: the blob in every frame of a clip, measured (video/blob_metrics.hpp) into a
// metrics CSV whose columns carry the simulation's names where the quantity is the same.
//   time_s                       since the release (frame time − t0)
//   front_depth_m, rear_depth_m, centroid_depth_m   below the liquid surface
//   front_z_m, front_vz_m_s      the front as height above the tank floor is unknown here: front_z_m is
//                                −front_depth_m (z up, 0 at the surface) and front_vz_m_s its smoothed
//                                derivative (negative falling), as in the simulation's metrics.csv
//   front_interval_velocity_m_s  the paper's v = s/t over 5-frame intervals (positive down)
//   width_m, width_5_95_m, height_m, area_m2, fragments
// and, beside it, <out>.width_profile.csv: time_s, depth_m, width_m for every image row of the blob.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "app/cli/commands.hpp"
#include "app/film/footage_calibration.hpp"
#include "app/film/footage_series.hpp"
#include "engine/errors.hpp"
#include "engine/file_util.hpp"
#include "video/blob_metrics.hpp"
#include "video/footage.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {
namespace {

struct MeasureOptions {
  std::string footage, calib, out;
  double mm_per_px = 0, surface_row = 0, release_time = 0;
  CLI::Option *mm_option = nullptr, *row_option = nullptr, *release_option = nullptr;
};

int measure(const MeasureOptions& o) {
  // An option given is used, whatever its value (resolve_calibration checks it), never taken as "not given".
  CalibrationOverrides given;
  if (o.mm_option->count()) given.mm_per_px = o.mm_per_px;
  if (o.row_option->count()) given.surface_row = o.surface_row;
  if (o.release_option->count()) given.release_time = o.release_time;
  const FootageCalibration cal = resolve_calibration(o.footage, o.calib, given);
  const BlobSeries series = measure_footage(o.footage, cal);
  const std::string out = o.out.empty() ? fs::path(o.footage).replace_extension(".metrics.csv").string() : o.out;
  const std::string profile = fs::path(out).replace_extension(".width_profile.csv").string();
  write_file_atomically(out, series_csv(series));
  write_file_atomically(profile, width_profile_csv(series, cal.scale.m_per_px));
  std::printf("%s: %zu frames, release at %.3f s, %s (width profiles: %s)\n", o.footage.c_str(), series.blob.size(),
              series.release, out.c_str(), profile.c_str());
  return 0;
}

}  // namespace

Command add_measure_command(CLI::App& app) {
  auto* sub =
      app.add_subcommand("measure", "Measure the blob in every frame of a clip (front, widths, area, fragments)");
  auto o = std::make_shared<MeasureOptions>();
  sub->add_option("footage", o->footage, "The clip (.mp4, .mov, .avi, ...)")->required();
  sub->add_option("--calib", o->calib, "Calibration TOML (default: the clip's sidecar <clip>.calib.toml)");
  o->mm_option = sub->add_option("--mm-per-px", o->mm_per_px, "Scale, mm per pixel (overrides the calibration)");
  o->row_option =
      sub->add_option("--surface-row", o->surface_row, "Image row of the liquid surface (overrides the calibration)");
  o->release_option =
      sub->add_option("--release-time", o->release_time, "Release time in the clip, s (default: detected)");
  sub->add_option("--out", o->out, "Metrics CSV (default: <clip>.metrics.csv)");
  return [o] { return measure(*o); };
}

}  // namespace cohesim::app
