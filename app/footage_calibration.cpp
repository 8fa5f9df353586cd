#include "app/footage_calibration.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <toml++/toml.h>

#include "engine/errors.hpp"

namespace cohesim::app {

FootageCalibration read_calibration(const std::string& path) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  FootageCalibration c;
  static const char* known[] = {"mm_per_px", "surface_row", "roi", "polarity", "threshold", "background", "release_time",
                                "open_px", "min_fragment_px", "scale_points", "scale_distance_mm", "tank_width_px",
                                "tank_width_mm", "camera", "distance_mm", "focal_length_px", "blur_px"};
  for (const auto& [key, value] : t) {
    if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return key.str() == k; }) == std::end(known))
      throw InputError(path + ": unknown key '" + std::string(key.str()) + "'");
    (void)value;
  }
  // The camera model.
  const std::string camera = t["camera"].value_or(std::string("orthographic"));
  if (camera != "orthographic" && camera != "perspective")
    throw InputError(path + ": 'camera' = \"" + camera + "\" (orthographic, perspective)");
  c.perspective = camera == "perspective";
  if (c.perspective) {
    const auto d = t["distance_mm"].value<double>(), f = t["focal_length_px"].value<double>();
    if (!d || !f || !(*d > 0) || !(*f > 0))
      throw InputError(path + ": a perspective camera needs 'distance_mm' > 0 and 'focal_length_px' > 0");
    c.distance_m = *d * 1e-3, c.focal_px = *f;
  }
  // The scale: given, or from two image points a known distance apart, or from the tank's inner width, or
  // from the lens (on the mid-plane).
  auto mm = t["mm_per_px"].value<double>();
  if (!mm && c.perspective) mm = c.distance_m * 1e3 / c.focal_px;
  if (!mm) {
    if (const toml::array* pts = t["scale_points"].as_array()) {
      const auto d = t["scale_distance_mm"].value<double>();
      double xy[4];
      bool ok = pts->size() == 2 && d && *d > 0;
      for (size_t i = 0; ok && i < 2; ++i) {
        const toml::array* p = (*pts)[i].as_array();
        ok = p && p->size() == 2 && (*p)[0].value<double>() && (*p)[1].value<double>();
        if (ok) xy[2 * i] = *(*p)[0].value<double>(), xy[2 * i + 1] = *(*p)[1].value<double>();
      }
      if (!ok) throw InputError(path + ": 'scale_points' must be [[x1, y1], [x2, y2]] with 'scale_distance_mm' > 0");
      const double px = std::hypot(xy[2] - xy[0], xy[3] - xy[1]);
      if (px <= 0) throw InputError(path + ": the two 'scale_points' coincide");
      mm = *d / px;
    } else if (const auto tw = t["tank_width_px"].value<double>()) {
      if (!(*tw > 0)) throw InputError(path + ": 'tank_width_px' must be positive");
      mm = t["tank_width_mm"].value_or(60.0) / *tw;  // the paper's tank: 60 mm inside
    }
  }
  const auto row = t["surface_row"].value<double>();
  if (!mm || !(*mm > 0)) throw InputError(path + ": give the scale: 'mm_per_px' > 0, 'scale_points' with 'scale_distance_mm', or 'tank_width_px'");
  if (!row) throw InputError(path + ": 'surface_row' is missing");
  c.scale.m_per_px = *mm * 1e-3, c.scale.surface_row = *row;
  if (const toml::array* roi = t["roi"].as_array()) {
    if (roi->size() != 4) throw InputError(path + ": 'roi' must be [x, y, w, h]");
    int v[4];
    for (size_t i = 0; i < 4; ++i) {
      const auto n = (*roi)[i].value<int64_t>();
      if (!n || *n < 0) throw InputError(path + ": 'roi' must be 4 non-negative integers");
      v[i] = int(*n);
    }
    c.scale.roi_x = v[0], c.scale.roi_y = v[1], c.scale.roi_w = v[2], c.scale.roi_h = v[3];
  }
  const std::string pol = t["polarity"].value_or(std::string("detect"));
  if (pol == "detect") c.scale.polarity = video::Polarity::detect;
  else if (pol == "dark_on_bright") c.scale.polarity = video::Polarity::dark_on_bright;
  else if (pol == "bright_on_dark") c.scale.polarity = video::Polarity::bright_on_dark;
  else throw InputError(path + ": 'polarity' = \"" + pol + "\" (detect, dark_on_bright, bright_on_dark)");
  c.scale.threshold = t["threshold"].value_or(0.0);
  c.scale.open_px = int(t["open_px"].value_or(int64_t(3)));
  c.scale.min_fragment_px = int(t["min_fragment_px"].value_or(int64_t(6)));
  if (c.scale.open_px < 0 || c.scale.min_fragment_px < 1) throw InputError(path + ": 'open_px' must be >= 0 and 'min_fragment_px' >= 1");
  c.background = t["background"].value_or(std::string("median"));
  if (c.background != "median" && c.background != "pre_release" && c.background != "none")
    throw InputError(path + ": 'background' = \"" + c.background + "\" (median, pre_release, none)");
  c.release_time = t["release_time"].value_or(-1.0);
  c.blur_px = t["blur_px"].value_or(0.0);
  if (!(c.blur_px >= 0 && c.blur_px <= 20)) throw InputError(path + ": 'blur_px' must be in [0, 20] (a Gaussian sigma, pixels)");
  return c;
}

std::string calibration_text_with(const std::string& text, const std::string& key, double value, const std::string& comment) {
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line)) {
    const size_t first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line.compare(first, key.size(), key) == 0 &&
        line.find_first_not_of(" \t", first + key.size()) == line.find('=', first)) continue;
    out += line + "\n";
  }
  char number[40];  // the shortest text that reads back as the value
  const auto end = std::to_chars(number, number + sizeof number, value).ptr;
  return out + key + " = " + std::string(number, end) + "  # " + comment + "\n";
}

std::string sidecar_of(const std::string& footage) {
  // clip.calib.toml beside clip.mp4, or clip.mp4.calib.toml.
  const std::filesystem::path f(footage);
  for (const std::filesystem::path& s : {std::filesystem::path(f).replace_extension(".calib.toml"),
                                         std::filesystem::path(footage + ".calib.toml")})
    if (std::filesystem::is_regular_file(s)) return s.string();
  return "";
}

FootageCalibration resolve_calibration(const std::string& footage, const std::string& calib, double mm_per_px,
                                       double surface_row, double release_time) {
  FootageCalibration cal;
  const std::string sidecar = calib.empty() ? sidecar_of(footage) : calib;
  if (!calib.empty() && !std::filesystem::is_regular_file(calib)) throw InputError("calibration " + calib + " does not exist");
  if (!sidecar.empty()) cal = read_calibration(sidecar);
  if (sidecar.empty() && (mm_per_px <= 0 || surface_row < 0))
    throw InputError("no calibration for " + footage + ": give --calib FILE, a sidecar " +
                     std::filesystem::path(footage).replace_extension(".calib.toml").string() +
                     ", or --mm-per-px and --surface-row");
  if (mm_per_px > 0) cal.scale.m_per_px = mm_per_px * 1e-3;
  if (surface_row >= 0) cal.scale.surface_row = surface_row;
  if (release_time >= 0) cal.release_time = release_time;
  return cal;
}

}  // namespace cohesim::app
