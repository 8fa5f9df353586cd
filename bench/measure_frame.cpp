// Blob metrics on a 1920×1080 frame (a textured blob of ~20% of the frame height on an uneven backlight,
// with noise), against a background image: ms per frame, mean over FRAMES after the first; and, with a
// clip given, decode-plus-measure throughput in frames per second.
// Usage: bench_measure_frame [FRAMES=50] [CLIP.mp4]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "video/blob_metrics.hpp"
#include "video/footage.hpp"

using namespace cohesim::video;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 50;
  const int w = 1920, h = 1080;
  std::vector<uint8_t> bg(size_t(w) * h * 3), img;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 3.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        bg[(size_t(y) * w + x) * 3 + c] = uint8_t(170 + 50 * std::exp(-((x - 960.0) * (x - 960.0)) / 8e5));
  img = bg;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double dx = (x - 900) / 160.0, dy = (y - 500) / 110.0;
      if (dx * dx + dy * dy < 1.0 && (x * 31 + y * 17) % 7 != 0)
        for (int c = 0; c < 3; ++c) img[(size_t(y) * w + x) * 3 + c] = uint8_t(std::clamp(50 + noise(rng), 0.0, 255.0));
    }
  ImageScale s;
  s.m_per_px = 5e-5, s.surface_row = 40;
  double ms = 0;
  BlobMeasurement m;
  for (int f = 0; f < frames; ++f) {
    const auto t0 = Clock::now();
    m = measure_blob(img.data(), w, h, s, bg.data());
    if (f > 0) ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  }
  std::printf("blob metrics, 1920x1080 with background: %.2f ms per frame (%d frames; front %.2f mm, width %.2f mm)\n",
              ms / std::max(1, frames - 1), frames - 1, m.front_depth_m * 1e3, m.width_m * 1e3);
  if (argc > 2) {
    Footage clip(argv[2]);
    Frame fr;
    int n = 0;
    const auto t0 = Clock::now();
    std::vector<uint8_t> first;
    while (clip.next(fr)) {
      if (first.empty()) first = fr.rgb;
      measure_blob(fr.rgb.data(), fr.width, fr.height, s, first.data());
      ++n;
    }
    const double sec = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf("decode + measure %s (%dx%d): %d frames in %.2f s, %.1f frames/s\n", argv[2], clip.info().width,
                clip.info().height, n, sec, n / sec);
  }
}
