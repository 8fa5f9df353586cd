#include "app/gui/footage_view.hpp"

#include <algorithm>
#include <cmath>

#include "app/film/blob_map.hpp"
#include "engine/errors.hpp"

namespace cohesim::app::gui {
FootageView::FootageView(const std::string& path)
    : path_(path),
      calibration_(resolve_calibration(path)),
      series_(measure_footage(path, calibration_)),
      reader_(path) {
  if (series_.time.empty()) throw InputError(path + ": the clip has no frames");
}

int64_t FootageView::frame_at(double t) const {
  const auto it = std::upper_bound(series_.time.begin(), series_.time.end(), t + 1e-9);
  return std::max<int64_t>(0, int64_t(it - series_.time.begin()) - 1);
}

const video::Frame& FootageView::frame(int64_t index) {
  if (index == decoded_) return frame_;
  if (index != decoded_ + 1 && !reader_.seek(index))
    throw InputError(path_ + ": cannot seek to frame " + std::to_string(index));
  if (!reader_.next(frame_)) throw InputError(path_ + ": frame " + std::to_string(index) + " cannot be read");
  decoded_ = index;
  return frame_;
}

const std::vector<uint8_t>& FootageView::empty_tank() {
  if (empty_tank_.empty()) empty_tank_ = clip_empty_tank(path_);
  return empty_tank_;
}

render::Image crop_columns(const render::Image& image, int x0, int x1) {
  x0 = std::clamp(x0, 0, image.width), x1 = std::clamp(x1, x0, image.width);
  render::Image out;
  out.width = x1 - x0, out.height = image.height;
  out.rgb.resize(size_t(out.width) * size_t(out.height) * 3);
  for (int y = 0; y < image.height; ++y)
    std::copy_n(image.at(x0, y), size_t(out.width) * 3, &out.rgb[size_t(y) * size_t(out.width) * 3]);
  return out;
}

}  // namespace cohesim::app::gui
