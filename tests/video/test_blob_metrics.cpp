// Blob metrics on synthetic images of known blobs: exact to a pixel, and to a tenth of one where the lens
// blurs the edge; a blob moving at a known speed gives that speed, read as the paper reads it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "video/blob_metrics.hpp"

using namespace cohesim::video;

namespace {

struct Picture {
  int w, h;
  std::vector<uint8_t> rgb;
  Picture(int w_, int h_, uint8_t grey) : w(w_), h(h_), rgb(size_t(w_) * size_t(h_) * 3, grey) {}
  void disc(double cx, double cy, double r, uint8_t grey) {  // pixels whose centre lies inside
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if ((x + 0.5 - cx) * (x + 0.5 - cx) + (y + 0.5 - cy) * (y + 0.5 - cy) < r * r)
          for (int c = 0; c < 3; ++c) rgb[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(c)] = grey;
  }
  // A disc as a lens images it: each pixel the mean of 8 × 8 samples (the fraction of it the disc covers).
  void smooth_disc(double cx, double cy, double r, uint8_t grey) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        int in = 0;
        for (int a = 0; a < 8; ++a)
          for (int b = 0; b < 8; ++b) in += std::hypot(x + (a + 0.5) / 8 - cx, y + (b + 0.5) / 8 - cy) < r;
        for (int c = 0; c < 3; ++c) {
          uint8_t& v = rgb[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(c)];
          v = uint8_t(std::lround(v + (grey - v) * in / 64.0));
        }
      }
  }
  void noise(double sigma, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, sigma);
    for (auto& v : rgb) v = uint8_t(std::clamp(v + n(rng), 0.0, 255.0));
  }
};

}  // namespace

TEST(BlobMetrics, KnownDiscsGiveExactMetrics) {
  ImageScale s;
  s.m_per_px = 1e-4, s.surface_row = 20;
  for (bool dark : {true, false}) {
    Picture p(640, 360, dark ? 220 : 30);
    p.disc(300.0, 150.0, 40.0, dark ? 40 : 230);
    p.noise(4.0, 7);
    const BlobMeasurement m = measure_blob(p.rgb.data(), p.w, p.h, s);
    ASSERT_TRUE(m.found);
    EXPECT_EQ(m.polarity, dark ? Polarity::dark_on_bright : Polarity::bright_on_dark);
    EXPECT_EQ(m.fragments, 1);
    EXPECT_NEAR(m.front_depth_m, (150 + 40 - 20) * 1e-4, 1e-4);  // ±1 px
    EXPECT_NEAR(m.rear_depth_m, (150 - 40 - 20) * 1e-4, 1e-4);
    EXPECT_NEAR(m.width_m, 80 * 1e-4, 1e-4);
    EXPECT_NEAR(m.height_m, 80 * 1e-4, 1e-4);
    EXPECT_NEAR(m.centroid_depth_m, (150 - 20) * 1e-4, 0.2e-4);
    EXPECT_NEAR(m.centroid_x_m, 300 * 1e-4, 0.2e-4);
    EXPECT_NEAR(m.area_m2, M_PI * 40 * 40 * 1e-8, 0.01 * M_PI * 40 * 40 * 1e-8);
    // The middle row of the profile is the diameter.
    EXPECT_NEAR(m.width_profile_m[m.width_profile_m.size() / 2], 80 * 1e-4, 1e-4);
  }
}

TEST(BlobMetrics, FragmentsAreCountedAndTheFrontIsTheLowest) {
  ImageScale s;
  s.m_per_px = 2e-4, s.surface_row = 0;
  Picture p(400, 400, 210);
  p.disc(200, 100, 30, 30);
  p.disc(120, 250, 8, 30);  // a fragment below
  p.disc(300, 60, 5, 30);   // and one above
  const BlobMeasurement m = measure_blob(p.rgb.data(), p.w, p.h, s);
  EXPECT_EQ(m.fragments, 3);
  EXPECT_NEAR(m.front_depth_m, 258 * 2e-4, 2e-4);
  EXPECT_NEAR(m.width_m, (305 - 112) * 2e-4, 2e-4);  // from the left fragment (x ≥ 112) to the right one (x < 305)
  // The 5-95% extent ignores the small fragments' few pixels.
  EXPECT_LT(m.width_5_95_m, 0.8 * m.width_m);
}

TEST(BlobMetrics, BackgroundSubtractionFindsAFaintBlobOnAnUnevenBacklight) {
  ImageScale s;
  s.m_per_px = 1e-4, s.surface_row = 0;
  Picture bg(320, 240, 0);
  for (int y = 0; y < bg.h; ++y)
    for (int x = 0; x < bg.w; ++x)
      for (int c = 0; c < 3; ++c)
        bg.rgb[(size_t(y) * 320 + size_t(x)) * 3 + size_t(c)] = uint8_t(120 + 0.4 * x);  // a ramp
  Picture p = bg;
  for (int y = 0; y < p.h; ++y)
    for (int x = 0; x < p.w; ++x)
      if ((x + 0.5 - 160) * (x + 0.5 - 160) + (y + 0.5 - 120) * (y + 0.5 - 120) < 25 * 25)
        for (int c = 0; c < 3; ++c) p.rgb[(size_t(y) * 320 + size_t(x)) * 3 + size_t(c)] -= 40;
  const BlobMeasurement m = measure_blob(p.rgb.data(), p.w, p.h, s, bg.rgb.data());
  ASSERT_TRUE(m.found);
  EXPECT_EQ(m.fragments, 1);
  EXPECT_NEAR(m.front_depth_m, 145 * 1e-4, 1e-4);
  EXPECT_NEAR(m.width_m, 50 * 1e-4, 1e-4);
}

TEST(BlobMetrics, ABlobMovingAtAKnownSpeedGivesThatSpeed) {
  // 0.08 m/s at 25 fps, 0.1 mm a pixel: 32 px a frame.
  ImageScale s;
  s.m_per_px = 1e-4, s.surface_row = 10;
  const double v = 0.08, fps = 25.0;
  std::vector<double> depth;
  for (int f = 0; f < 20; ++f) {
    Picture p(200, 900, 200);
    p.disc(100, 60 + v / fps / s.m_per_px * f, 20, 40);
    depth.push_back(measure_blob(p.rgb.data(), p.w, p.h, s).front_depth_m);
  }
  const std::vector<double> iv = interval_velocity(depth, fps, 5), sv = smoothed_velocity(depth, fps, 5);
  EXPECT_TRUE(std::isnan(iv[4]));
  for (int f = 5; f < 20; ++f) EXPECT_NEAR(iv[size_t(f)], v, 1e-4 * fps / 5 + 1e-9) << f;  // ±1 px over 5 frames
  for (int f = 3; f < 17; ++f) EXPECT_NEAR(sv[size_t(f)], v, 2e-3) << f;
}

TEST(BlobMetrics, ABlurredEdgeIsReadToATenthOfAPixel) {
  // A disc stepped down and right by 0.1 px (and grown by 0.037 px) through a whole pixel: its edges follow it
  // to about a tenth of a pixel, where the last pixel above the threshold steps a whole one at a time (errors up
  // to half a pixel on an edge, a pixel on an extent). What is left is the edge's shape: the crossing is
  // interpolated linearly between pixel centres, and an edge smoothed over one pixel only (the sampled disc's)
  // is not linear across them (the lens's wider blur is closer to it).
  ImageScale s;
  s.m_per_px = 1e-4, s.surface_row = 0;
  double worst_front = 0, worst_width = 0, worst_rear = 0;
  for (int q = 0; q < 10; ++q) {
    const double cy = 100.0 + 0.1 * q, cx = 100.0 + 0.1 * q, r = 30.25 + 0.037 * q;
    Picture p(200, 200, 220);
    p.smooth_disc(cx, cy, r, 40);
    const BlobMeasurement m = measure_blob(p.rgb.data(), p.w, p.h, s);
    ASSERT_TRUE(m.found);
    worst_front = std::max(worst_front, std::abs(m.front_depth_m / s.m_per_px - (cy + r)));
    worst_rear = std::max(worst_rear, std::abs(m.rear_depth_m / s.m_per_px - (cy - r)));
    worst_width =
        std::max({worst_width, std::abs(m.width_m / s.m_per_px - 2 * r), std::abs(m.height_m / s.m_per_px - 2 * r)});
  }
  EXPECT_LT(worst_front, 0.15);
  EXPECT_LT(worst_rear, 0.15);
  EXPECT_LT(worst_width, 0.25);
}

TEST(BlobMetrics, ABlobCutByTheFrameSaysWhichEdgesItTouches) {
  ImageScale s;
  s.m_per_px = 1e-4, s.surface_row = 20;
  Picture inside(200, 120, 220);
  inside.disc(100.0, 50.0, 20.0, 40);  // rows 30-69, columns 80-119
  const BlobMeasurement a = measure_blob(inside.rgb.data(), inside.w, inside.h, s);
  ASSERT_TRUE(a.found);
  EXPECT_EQ(a.clear_top_px, 30);
  EXPECT_EQ(a.clear_bottom_px, 120 - 1 - 69);
  EXPECT_EQ(a.clear_left_px, 80);
  EXPECT_EQ(a.clear_right_px, 200 - 1 - 119);
  // The same disc half below the frame's bottom: the front is the last row, and the reading says so.
  Picture cut(200, 120, 220);
  cut.disc(100.0, 115.0, 20.0, 40);
  const BlobMeasurement b = measure_blob(cut.rgb.data(), cut.w, cut.h, s);
  ASSERT_TRUE(b.found);
  EXPECT_EQ(b.clear_bottom_px, 0);
  EXPECT_GT(b.clear_top_px, 0);
  EXPECT_NEAR(b.front_depth_m, (120 - 20) * 1e-4, 1e-4);  // at the frame's edge, not the disc's 135
}
