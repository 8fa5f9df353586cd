// The blob map's segmentation: a dark disc on a bright, noisy, uneven backlight is found with its area, and
// nothing brighter than the background is taken for the blob.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "app/film/blob_map.hpp"

using cohesim::app::blob_mask;

TEST(BlobMap, MaskOfADarkDiscHasItsArea) {
  const int w = 200, h = 150, r = 30;
  const double pi = std::acos(-1.0);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 4.0);
  std::vector<uint8_t> background(size_t(w * h * 3)), frame(background.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double light = 230 - 30.0 * x / w;  // a gradient
      const bool disc = (x - 100) * (x - 100) + (y - 70) * (y - 70) <= r * r;
      const bool glare = x > 170 && y < 20;  // brighter than the background: not a blob
      for (int c = 0; c < 3; ++c) {
        background[size_t((y * w + x) * 3 + c)] = uint8_t(light);
        frame[size_t((y * w + x) * 3 + c)] = uint8_t(std::clamp(disc    ? 40 + noise(rng)
                                                                : glare ? 255.0
                                                                        : light + noise(rng),
                                                                0.0, 255.0));
      }
    }
  const auto mask = blob_mask(frame, background);
  int inside = 0, in_glare = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      inside += mask[size_t(y * w + x)], in_glare += mask[size_t(y * w + x)] && x > 170 && y < 20;
  EXPECT_NEAR(inside, pi * r * r, 0.03 * pi * r * r);
  EXPECT_EQ(in_glare, 0);
}
