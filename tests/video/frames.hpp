// Test frames for the video suites: a moving pattern that tells frame n from its neighbours, and PSNR.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace cohesim::test {

// Frame n: a smooth background and a dark square whose position encodes n.
inline std::vector<uint8_t> moving_square(int w, int h, int n) {
  std::vector<uint8_t> rgb(size_t(w) * size_t(h) * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = &rgb[(size_t(y) * size_t(w) + size_t(x)) * 3];
      const bool square = x >= 8 * n && x < 8 * n + 16 && y >= 40 && y < 56;
      p[0] = uint8_t(square ? 20 : 200 + 40 * std::sin(0.05 * x));
      p[1] = uint8_t(square ? 30 : 128 + 100 * std::cos(0.03 * y));
      p[2] = uint8_t(square ? 200 : (x + y + 3 * n) % 256 / 4 + 96);
    }
  return rgb;
}

// Peak signal-to-noise ratio of b against a, dB (99 when equal).
inline double psnr(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  double se = 0.0;
  for (size_t i = 0; i < a.size(); ++i) se += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
  return se == 0.0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 * double(a.size()) / se);
}

}  // namespace cohesim::test
