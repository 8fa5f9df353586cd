// The calibration of a clip, kept beside it as `<clip>.calib.toml` (or `<clip>.mp4.calib.toml`) and found
// automatically:
//   mm_per_px = 0.05          # scale (orthographic camera); or from two points a known distance apart,
//                             #   scale_points = [[x1, y1], [x2, y2]], scale_distance_mm = 50.0,
//                             # or from the tank's inner width, tank_width_px = 1200 (tank_width_mm = 60)
//   surface_row = 112.0       # image row of the liquid surface
//   roi = [x, y, w, h]        # region of interest, pixels (optional: the whole frame)
//   polarity = "detect"       # or "dark_on_bright" (a backlit blob), "bright_on_dark"
//   threshold = 0             # grey levels; 0: Otsu
//   open_px = 3               # opening against sensor noise (0: none); min_fragment_px = 6
//   background = "median"     # the temporal median of the frames from the release on (the resting blob
//                             # stays put before it), "pre_release" (frames before t0), or "none"
//                             # (the grey level alone: a clean backlight, or a blob that barely moves)
//   release_time = -1.0       # s into the clip; < 0: detected from the onset of motion
//   camera = "orthographic"   # or "perspective", with distance_mm (lens to the tank's mid-plane) and
//                             # focal_length_px; mm_per_px then defaults to distance_mm / focal_length_px
//   blur_px = 0.0             # the lens's blur, a Gaussian sigma in pixels (its point-spread function, as
//                             # measured on a target): runs filmed through this camera are blurred as much
// Each value is checked as read (a number where one is due, finite, in its range) and against the clip it
// belongs to (check_calibration): a wrong value is refused by name, never used.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "video/blob_metrics.hpp"
#include "video/footage.hpp"

namespace cohesim::app {

struct FootageCalibration {
  video::ImageScale scale;
  // The camera: orthographic (scale only), or a pinhole `distance` in front of the tank's mid-plane with a
  // focal length in pixels (the scale on the mid-plane is then distance / focal length).
  bool perspective = false;
  double distance_m = 0.0, focal_px = 0.0;
  std::string background = "median";
  double release_time = -1.0;
  double blur_px = 0.0;  // the point-spread function's sigma, pixels
  // Where the values came from, for messages: the file read ("" when none), the key that gave the scale, and
  // the command-line options that overrode a value (key -> "--option value").
  std::string file;
  std::string scale_key = "mm_per_px";
  std::map<std::string, std::string> options;
  // "FILE: 'key' = VALUE", "--option VALUE" or "'key' = VALUE (the default)": where a value came from.
  std::string source_of(const std::string& key, const std::string& value) const;
};

// Reads FILE (InputError naming the key or line when malformed, of the wrong type, not finite or out of range).
FootageCalibration read_calibration(const std::string& path);
// The same from the file's text; `path` names it in messages.
FootageCalibration parse_calibration(const std::string& text, const std::string& path);
// A calibration file's text with KEY set to VALUE: its own KEY lines dropped, `KEY = VALUE  # COMMENT`
// appended (a synthetic clip's sidecar states its release and its lens's blur).
std::string calibration_text_with(const std::string& text, const std::string& key, double value,
                                  const std::string& comment);
// The sidecar calibration of a clip if there is one ("" otherwise).
std::string sidecar_of(const std::string& footage);

// Values given on the command line, over the calibration's.
struct CalibrationOverrides {
  std::optional<double> mm_per_px, surface_row, release_time;
};
// The calibration a command uses: CALIB (or the clip's sidecar), then the values given on the command line
// (--mm-per-px finite > 0, --surface-row finite, --release-time finite >= 0). InputError when the clip (if
// named) does not exist, when there is no calibration, or for a bad value.
FootageCalibration resolve_calibration(const std::string& footage, const std::string& calib = "",
                                       const CalibrationOverrides& given = {});

// The calibration against the clip it belongs to (InputError naming the key and its file or option):
//  - the scale gives a plausible field of view: the frame's larger side between kFieldOfViewMin and Max;
//  - surface_row within the image's rows [0, height]; the roi inside the frame;
//  - open_px below the region's smaller side, min_fragment_px at most its area;
//  - release_time (when set, >= 0) within the clip's duration.
inline constexpr double kFieldOfViewMin = 1e-3, kFieldOfViewMax = 10.0;  // m
void check_calibration(const FootageCalibration& c, const video::FootageInfo& clip, const std::string& footage);

}  // namespace cohesim::app
