#include "render/colour_map.hpp"

#include <algorithm>
#include <cmath>

namespace cohesim::render {

Rgb colour_at(double s) {
  // Anchors of viridis at 0, 1/4, 1/2, 3/4, 1, linearly interpolated in sRGB.
  static const Rgb anchors[5] = {{0.267f, 0.005f, 0.329f},
                                 {0.229f, 0.322f, 0.546f},
                                 {0.128f, 0.567f, 0.551f},
                                 {0.369f, 0.789f, 0.383f},
                                 {0.993f, 0.906f, 0.144f}};
  const double t = std::clamp(std::isfinite(s) ? s : 0.0, 0.0, 1.0) * 4.0;
  const int i = std::min(3, int(t));
  const float f = float(t - i);
  Rgb c;
  for (size_t a = 0; a < 3; ++a) c[a] = anchors[i][a] * (1 - f) + anchors[i + 1][a] * f;
  return c;
}

Range range_of(const std::vector<double>& values) {
  if (values.empty()) return {};
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  return {*lo, *hi};
}

}  // namespace cohesim::render
