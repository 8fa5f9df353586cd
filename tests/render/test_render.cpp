// The renderer, off screen (OSMesa): a sphere lands where its camera says, in every view; colour ranges
// are the data's.
#include <gtest/gtest.h>

#include <cmath>

#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"

using namespace cohesim;
using namespace cohesim::render;

namespace {

// The centroid of the pixels that differ from the background, and how many there are.
struct Blob {
  double x = 0, y = 0;
  size_t pixels = 0;
};
Blob foreground(const Image& img, const Style& style) {
  Blob b;
  const int bg[3] = {int(std::lround(style.background[0] * 255)), int(std::lround(style.background[1] * 255)),
                     int(std::lround(style.background[2] * 255))};
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const uint8_t* p = img.at(x, y);
      if (std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) > 6)
        b.x += x + 0.5, b.y += y + 0.5, ++b.pixels;
    }
  if (b.pixels) b.x /= double(b.pixels), b.y /= double(b.pixels);
  return b;
}

}  // namespace

TEST(Render, SphereCentroidIsItsProjectionInEveryView) {
  const int w = 640, h = 480;
  auto ctx = make_offscreen_context(w, h);
  Renderer renderer;
  Scene scene;
  scene.box = {0.06, 0.06, 0.2};
  const Vec3 centre{0.021, 0.037, 0.143};
  scene.particles.position = {centre};
  scene.particles.radius = {1.5e-3};
  Style style;
  style.tank = false;
  style.annotations = false;
  const Camera cameras[] = {front_camera(scene.box, w, h), top_camera(scene.box, w, h),
                            orbit_camera(scene.box, 35, 20, 0.3, w, h),
                            look_at_camera({0.03, -0.25, 0.12}, {0.03, 0.03, 0.12}, {0, 0, 1}, 40, w, h)};
  const char* names[] = {"front", "top", "orbit", "virtual camera"};
  for (size_t v = 0; v < 4; ++v) {
    renderer.draw(scene, cameras[v], style);
    const Blob b = foreground(ctx->read_frame(), style);
    const Eigen::Vector2d expected = cameras[v].project(centre);
    // The disc covers about π (r · pixels per metre)² pixels.
    const double r_px = 1.5e-3 * cameras[v].pixels_per_metre(centre);
    ASSERT_GT(r_px, 3.0) << names[v];
    EXPECT_NEAR(double(b.pixels), M_PI * r_px * r_px, 0.15 * M_PI * r_px * r_px + 8) << names[v];
    EXPECT_NEAR(b.x, expected.x(), 1.0) << names[v];
    EXPECT_NEAR(b.y, expected.y(), 1.0) << names[v];
  }
}

TEST(Render, ColourRangeIsTheDataRange) {
  Scene scene;
  scene.particles.position = {{0.01, 0.01, 0.05}, {0.02, 0.02, 0.15}, {0.03, 0.03, 0.1}};
  scene.particles.radius = {3e-4, 3e-4, 3e-4};
  scene.particles.velocity = {{0, 0, -0.02}, {0.03, 0.04, 0}, {0, 0, 0}};
  Range r;
  scene.colour = ColourMode::speed;
  const auto c = particle_colours(scene, {}, &r);
  EXPECT_DOUBLE_EQ(r.lo, 0.0);
  EXPECT_DOUBLE_EQ(r.hi, 0.05);
  EXPECT_EQ(c[2], colour_at(0.0));  // the slowest takes the low end, the fastest the high end
  EXPECT_EQ(c[1], colour_at(1.0));
  scene.colour = ColourMode::height;
  particle_colours(scene, {}, &r);
  EXPECT_DOUBLE_EQ(r.lo, 0.05);
  EXPECT_DOUBLE_EQ(r.hi, 0.15);
}

TEST(Render, ImpossibleSizesAreRefused) {
  EXPECT_THROW(make_offscreen_context(0, 100), RenderError);
  EXPECT_THROW(make_offscreen_context(100000, 100), RenderError);
}
