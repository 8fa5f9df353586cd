#include "app/footage_calibration.hpp"

#include <algorithm>
#include <filesystem>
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
                                "open_px", "min_fragment_px"};
  for (const auto& [key, value] : t) {
    if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return key.str() == k; }) == std::end(known))
      throw InputError(path + ": unknown key '" + std::string(key.str()) + "'");
    (void)value;
  }
  const auto mm = t["mm_per_px"].value<double>();
  const auto row = t["surface_row"].value<double>();
  if (!mm || !(*mm > 0)) throw InputError(path + ": 'mm_per_px' must be a positive number");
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
  return c;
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
