#include "app/film/footage_calibration.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/file_util.hpp"

namespace cohesim::app {

namespace {

namespace fs = std::filesystem;

// An image side no camera exceeds, px: the bound of pixel values read before the clip is known.
constexpr int64_t kMaxSidePx = 1 << 16;

std::string number_text(double v) {
  char text[40];  // the shortest text that reads back as the value
  return std::string(text, std::to_chars(text, text + sizeof text, v).ptr);
}

// A value in a message: 6 significant digits.
std::string shown(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// A calibration table's values, each of its expected type and finite (InputError naming the key otherwise).
class Values {
 public:
  Values(const toml::table& t, const std::string& path) : t_(t), path_(path) {}
  [[noreturn]] void fail(const std::string& what) const { throw InputError(path_ + ": " + what); }
  double finite(const toml::node& n, const std::string& what) const {
    double v = 0;
    if (const auto* i = n.as_integer()) {
      v = double(i->get());
    } else if (const auto* f = n.as_floating_point()) {
      v = f->get();
    } else {
      fail(what + " must be a number");
    }
    if (!std::isfinite(v)) fail(what + " = " + shown(v) + " is not a finite number");
    return v;
  }
  std::optional<double> number(const char* key) const {
    const toml::node* n = t_.get(key);
    return n ? std::optional(finite(*n, quoted(key))) : std::nullopt;
  }
  // A number in [lo, hi] (`range` says so in the message).
  std::optional<double> number(const char* key, double lo, double hi, const std::string& range) const {
    const auto v = number(key);
    if (v && !(*v >= lo && *v <= hi)) fail(quoted(key) + " = " + shown(*v) + " must be " + range);
    return v;
  }
  int64_t integer(const toml::node& n, const std::string& what, int64_t lo, int64_t hi) const {
    const auto* i = n.as_integer();
    if (!i) fail(what + " must be an integer");
    if (i->get() < lo || i->get() > hi)
      fail(what + " = " + std::to_string(i->get()) + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
           "]");
    return i->get();
  }
  std::optional<int64_t> integer(const char* key, int64_t lo, int64_t hi) const {
    const toml::node* n = t_.get(key);
    return n ? std::optional(integer(*n, quoted(key), lo, hi)) : std::nullopt;
  }
  // One of `allowed` (the first when the key is absent).
  std::string word(const char* key, std::initializer_list<const char*> allowed) const {
    std::string list;
    for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    const toml::node* n = t_.get(key);
    if (!n) return *allowed.begin();
    const auto* s = n->as_string();
    if (!s) fail(quoted(key) + " must be a string (" + list + ")");
    for (const char* a : allowed)
      if (s->get() == a) return a;
    fail(quoted(key) + " = \"" + printable(s->get()) + "\" (" + list + ")");
  }
  static std::string quoted(const std::string& key) { return "'" + key + "'"; }

 private:
  const toml::table& t_;
  const std::string& path_;
};

}  // namespace

FootageCalibration read_calibration(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError("calibration " + path + " does not exist");
  return parse_calibration(read_file(path), path);
}

FootageCalibration parse_calibration(const std::string& text, const std::string& path) {
  toml::table t;
  try {
    t = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) + ": " + printable(e.description()));
  }
  const Values v(t, path);
  FootageCalibration c;
  c.file = path;
  static const char* known[] = {
      "mm_per_px",         "surface_row",   "roi",           "polarity",        "threshold",
      "background",        "release_time",  "open_px",       "min_fragment_px", "scale_points",
      "scale_distance_mm", "tank_width_px", "tank_width_mm", "camera",          "distance_mm",
      "focal_length_px",   "blur_px"};
  for (const auto& [key, value] : t) {
    if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return key.str() == k; }) ==
        std::end(known))
      v.fail("unknown key '" + printable(key.str()) + "'");
    (void)value;
  }
  // The camera model.
  c.perspective = v.word("camera", {"orthographic", "perspective"}) == "perspective";
  if (c.perspective) {
    const auto d = v.number("distance_mm"), f = v.number("focal_length_px");
    if (!d || !f || !(*d > 0) || !(*f > 0))
      v.fail("a perspective camera needs 'distance_mm' > 0 and 'focal_length_px' > 0");
    c.distance_m = *d * 1e-3, c.focal_px = *f;
  }
  // The scale: given, or from two image points a known distance apart, or from the tank's inner width, or
  // from the lens (on the mid-plane).
  auto mm = v.number("mm_per_px");
  if (!mm && c.perspective) mm = c.distance_m * 1e3 / c.focal_px, c.scale_key = "distance_mm / focal_length_px";
  if (!mm) {
    if (const toml::node* points = t.get("scale_points")) {
      const toml::array* pts = points->as_array();
      const auto d = v.number("scale_distance_mm");
      double xy[4];
      bool ok = pts && pts->size() == 2 && d && *d > 0;
      for (size_t i = 0; ok && i < 2; ++i) {
        const toml::array* p = (*pts)[i].as_array();
        ok = p && p->size() == 2;
        for (size_t j = 0; ok && j < 2; ++j) xy[2 * i + j] = v.finite((*p)[j], "'scale_points'");
        for (size_t j = 0; ok && j < 2; ++j)
          if (!(xy[2 * i + j] >= 0 && xy[2 * i + j] <= double(kMaxSidePx)))
            v.fail("'scale_points' must be image points, in [0, 65536]");
      }
      if (!ok) v.fail("'scale_points' must be [[x1, y1], [x2, y2]] with 'scale_distance_mm' > 0");
      const double px = std::hypot(xy[2] - xy[0], xy[3] - xy[1]);
      if (!(px > 0)) v.fail("the two 'scale_points' coincide");
      mm = *d / px, c.scale_key = "scale_points";
    } else if (const auto tw = v.number("tank_width_px")) {
      if (!(*tw > 0)) v.fail("'tank_width_px' must be positive");
      // The paper's tank: 60 mm inside.
      const double tank_mm = v.number("tank_width_mm", 0, 1e4, "a width in mm, in (0, 1e4]").value_or(60.0);
      if (!(tank_mm > 0)) v.fail("'tank_width_mm' must be positive");
      mm = tank_mm / *tw, c.scale_key = "tank_width_px";
    }
  }
  const auto row = v.number("surface_row");
  if (!mm || !(*mm > 0))
    v.fail("give the scale: 'mm_per_px' > 0, 'scale_points' with 'scale_distance_mm', or 'tank_width_px'");
  // A pixel no wider than the widest field of view (the clip bounds it further: check_calibration).
  if (!(*mm <= kFieldOfViewMax * 1e3))
    v.fail("'" + c.scale_key + "' gives " + shown(*mm) + " mm a pixel, more than a field of view");
  if (!row) v.fail("'surface_row' is missing");
  if (!(*row >= 0 && *row <= double(kMaxSidePx)))
    v.fail("'surface_row' = " + shown(*row) + " must be an image row, in [0, 65536]");
  c.scale.m_per_px = *mm * 1e-3, c.scale.surface_row = *row;
  if (const toml::node* node = t.get("roi")) {
    const toml::array* roi = node->as_array();
    if (!roi || roi->size() != 4) v.fail("'roi' must be [x, y, w, h]");
    int64_t r[4];
    static const char* names[] = {"x", "y", "w", "h"};
    for (size_t i = 0; i < 4; ++i)
      r[i] = v.integer((*roi)[i], std::string("'roi' ") + names[i], i < 2 ? 0 : 1, kMaxSidePx);
    c.scale.roi_x = int(r[0]), c.scale.roi_y = int(r[1]), c.scale.roi_w = int(r[2]), c.scale.roi_h = int(r[3]);
  }
  const std::string pol = v.word("polarity", {"detect", "dark_on_bright", "bright_on_dark"});
  c.scale.polarity = pol == "dark_on_bright"   ? video::Polarity::dark_on_bright
                     : pol == "bright_on_dark" ? video::Polarity::bright_on_dark
                                               : video::Polarity::detect;
  c.scale.threshold = v.number("threshold", 0, 255, "in [0, 255] grey levels (0: Otsu)").value_or(0.0);
  c.scale.open_px = int(v.integer("open_px", 0, kMaxSidePx).value_or(3));
  c.scale.min_fragment_px = int(v.integer("min_fragment_px", 1, std::numeric_limits<int>::max()).value_or(6));
  c.background = v.word("background", {"median", "pre_release", "none"});
  c.release_time = v.number("release_time").value_or(-1.0);
  c.blur_px = v.number("blur_px", 0, 20, "in [0, 20] (a Gaussian sigma, pixels)").value_or(0.0);
  return c;
}

std::string FootageCalibration::source_of(const std::string& key, const std::string& value) const {
  if (const auto o = options.find(key); o != options.end()) return o->second;
  const bool scale = key == "mm_per_px" && scale_key != "mm_per_px";
  const std::string what =
      scale ? "the scale from '" + scale_key + "', " + value + " mm a pixel," : "'" + key + "' = " + value;
  return file.empty() ? what + " (the default)" : file + ": " + what;
}

std::string calibration_text_with(const std::string& text, const std::string& key, double value,
                                  const std::string& comment) {
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line)) {
    const size_t first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line.compare(first, key.size(), key) == 0 &&
        line.find_first_not_of(" \t", first + key.size()) == line.find('=', first))
      continue;
    out += line + "\n";
  }
  return out + key + " = " + number_text(value) + "  # " + comment + "\n";
}

std::string sidecar_of(const std::string& footage) {
  // clip.calib.toml beside clip.mp4, or clip.mp4.calib.toml.
  const std::filesystem::path f(footage);
  for (const std::filesystem::path& s :
       {std::filesystem::path(f).replace_extension(".calib.toml"), std::filesystem::path(footage + ".calib.toml")})
    if (std::filesystem::is_regular_file(s)) return s.string();
  return "";
}

FootageCalibration resolve_calibration(const std::string& footage, const std::string& calib,
                                       const CalibrationOverrides& given) {
  std::error_code ec;
  if (!footage.empty() && !fs::exists(footage, ec)) throw InputError("clip " + footage + ": no such file");
  if (!footage.empty() && !fs::is_regular_file(footage, ec)) throw InputError("clip " + footage + ": not a file");
  if (given.mm_per_px && !(std::isfinite(*given.mm_per_px) && *given.mm_per_px > 0))
    throw InputError("--mm-per-px " + shown(*given.mm_per_px) +
                     ": the scale must be a finite number of mm a pixel > 0");
  if (given.surface_row && !std::isfinite(*given.surface_row))
    throw InputError("--surface-row " + shown(*given.surface_row) + ": must be a finite image row");
  if (given.release_time && !(std::isfinite(*given.release_time) && *given.release_time >= 0))
    throw InputError("--release-time " + shown(*given.release_time) +
                     ": must be a finite time >= 0 s into the clip (leave it out to detect the release)");
  FootageCalibration cal;
  const std::string sidecar = calib.empty() ? sidecar_of(footage) : calib;
  if (!calib.empty() && !fs::is_regular_file(calib, ec)) throw InputError("calibration " + calib + " does not exist");
  if (!sidecar.empty()) cal = read_calibration(sidecar);
  if (sidecar.empty() && (!given.mm_per_px || !given.surface_row))
    throw InputError("no calibration for " + footage + ": give --calib FILE, a sidecar " +
                     fs::path(footage).replace_extension(".calib.toml").string() +
                     ", or --mm-per-px and --surface-row");
  if (given.mm_per_px) {
    cal.scale.m_per_px = *given.mm_per_px * 1e-3;
    cal.options["mm_per_px"] = "--mm-per-px " + shown(*given.mm_per_px);
  }
  if (given.surface_row) {
    cal.scale.surface_row = *given.surface_row;
    cal.options["surface_row"] = "--surface-row " + shown(*given.surface_row);
  }
  if (given.release_time) {
    cal.release_time = *given.release_time;
    cal.options["release_time"] = "--release-time " + shown(*given.release_time);
  }
  return cal;
}

void check_calibration(const FootageCalibration& c, const video::FootageInfo& clip, const std::string& footage) {
  const int w = clip.width, h = clip.height;
  const std::string frame = footage + "'s " + std::to_string(w) + " x " + std::to_string(h) + " px frame";
  const double mm = c.scale.m_per_px * 1e3, field = std::max(w, h) * c.scale.m_per_px;
  if (!(field >= kFieldOfViewMin && field <= kFieldOfViewMax))
    throw InputError(c.source_of("mm_per_px", shown(mm)) + " makes " + frame + " " + shown(field) +
                     " m across (a plausible field of view: 1 mm to 10 m)");
  const double row = c.scale.surface_row;
  if (!(row >= 0 && row <= h))
    throw InputError(c.source_of("surface_row", shown(row)) + " is off " + frame + " (rows 0 to " + std::to_string(h) +
                     ")");
  const video::ImageScale& s = c.scale;
  const bool roi = s.roi_w > 0 && s.roi_h > 0;
  if (roi && (int64_t(s.roi_x) + s.roi_w > w || int64_t(s.roi_y) + s.roi_h > h))
    throw InputError(c.source_of("roi", "[" + std::to_string(s.roi_x) + ", " + std::to_string(s.roi_y) + ", " +
                                            std::to_string(s.roi_w) + ", " + std::to_string(s.roi_h) + "]") +
                     " reaches outside " + frame);
  const int rw = roi ? s.roi_w : w, rh = roi ? s.roi_h : h;
  const std::string region = roi ? "the roi (" + std::to_string(rw) + " x " + std::to_string(rh) + " px)" : frame;
  if (s.open_px >= std::min(rw, rh))
    throw InputError(c.source_of("open_px", std::to_string(s.open_px)) + " is not below the smaller side of " + region);
  if (int64_t(s.min_fragment_px) > int64_t(rw) * rh)
    throw InputError(c.source_of("min_fragment_px", std::to_string(s.min_fragment_px)) + " exceeds the area of " +
                     region);
  const double duration = clip.frames > 0 && clip.fps > 0 ? double(clip.frames) / clip.fps : clip.duration;
  if (c.release_time >= 0 && !(c.release_time <= duration))
    throw InputError(c.source_of("release_time", shown(c.release_time)) + " s is past the end of " + footage + " (" +
                     shown(duration) + " s)");
}

}  // namespace cohesim::app
