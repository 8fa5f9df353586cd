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

TEST(Render, AnalyticVelocitySliceRendersToItsColours) {
  // u = (0, 0, −U (x/L)²) on a 12 × 40 slice: each cell, sampled at its centre on screen, shows the colour
  // map at its speed over the field's range.
  const int w = 400, h = 800;
  auto ctx = make_offscreen_context(w, h);
  Renderer renderer;
  Scene scene;
  scene.box = {0.06, 0.06, 0.2};
  LiquidSlice s;
  s.origin = {0.0, 0.03, 0.0}, s.nx = 12, s.nz = 40, s.dx = 0.005, s.dz = 0.005;
  for (int k = 0; k < s.nz; ++k)
    for (int i = 0; i < s.nx; ++i) {
      const double x = (i + 0.5) * s.dx / 0.06;
      s.velocity.push_back({0.0, 0.0, -0.1 * x * x * (1.0 + 0.01 * k)});
    }
  scene.slice = s;
  Style style;
  style.tank = false, style.annotations = false, style.arrows_across = 0;
  const Camera cam = front_camera(scene.box, w, h);
  renderer.draw(scene, cam, style);
  const Image img = ctx->read_frame();
  const Range r = range_of(slice_speeds(s));
  EXPECT_NEAR(r.lo, 0.1 / 576.0, 1e-12);                             // the slowest cell: x = 1/24 L, k = 0
  EXPECT_NEAR(r.hi, 0.1 * (23.0 / 24) * (23.0 / 24) * 1.39, 1e-12);  // the fastest: x = 23/24 L, k = 39
  int checked = 0;
  for (int k = 1; k < s.nz; k += 5)
    for (int i = 0; i < s.nx; i += 3) {
      const Eigen::Vector2d p = cam.project({(i + 0.5) * s.dx, 0.03, (k + 0.5) * s.dz});
      const uint8_t* px = img.at(int(p.x()), int(p.y()));
      const Rgb want = colour_at((norm(s.at(i, k)) - r.lo) / (r.hi - r.lo));
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(px[a], 255.0 * want[size_t(a)], 1.5) << i << " " << k;
      ++checked;
    }
  EXPECT_GT(checked, 20);
}

TEST(Render, ClusterColoursTellTheBlobFromItsFragments) {
  Scene scene;
  scene.colour = ColourMode::cluster;
  const double r = 2.65e-4;
  for (int i = 0; i < 5; ++i) scene.particles.position.push_back({0.01 + 1.9 * r * i, 0.03, 0.1});  // the blob
  for (int i = 0; i < 2; ++i) scene.particles.position.push_back({0.04 + 1.9 * r * i, 0.03, 0.1});  // a fragment
  scene.particles.position.push_back({0.03, 0.01, 0.05});                                           // alone
  scene.particles.radius.assign(scene.particles.position.size(), r);
  Style style;
  Range range;
  const auto c = particle_colours(scene, style, &range);
  EXPECT_EQ(range.hi, 3.0);  // three clusters
  for (int i = 0; i < 5; ++i) EXPECT_EQ(c[size_t(i)], style.particle);
  EXPECT_EQ(c[5], c[6]);
  EXPECT_NE(c[5], style.particle);
  EXPECT_NE(c[7], c[5]);
  EXPECT_NE(c[7], style.particle);
}

TEST(Render, FootageQuadShowsTheImageWhereAsked) {
  const int w = 320, h = 200;
  auto ctx = make_offscreen_context(w, h);
  Renderer renderer;
  Image img;
  img.width = 4, img.height = 2;
  img.rgb = {255, 0, 0, 0,   255, 0,   0,   0,   255, 255, 255, 0,     // top row: red, green, blue, yellow
             0,   0, 0, 128, 128, 128, 255, 255, 255, 0,   255, 255};  // bottom row: black, grey, white, cyan
  Scene empty;
  Style style;
  style.tank = false, style.annotations = false;
  renderer.draw(empty, front_camera(empty.box, w, h), style);
  renderer.draw_image(img, 40, 20, 240, 120, w, h, false);  // 4 × 2 texels onto 200 × 100 pixels
  const Image out = ctx->read_frame();
  for (int ty = 0; ty < 2; ++ty)
    for (int tx = 0; tx < 4; ++tx) {
      const uint8_t* p = out.at(40 + 50 * tx + 25, 20 + 50 * ty + 25);
      const uint8_t* want = &img.rgb[size_t(ty * 4 + tx) * 3];
      for (int a = 0; a < 3; ++a) EXPECT_EQ(p[a], want[a]) << tx << " " << ty;
    }
  const uint8_t* outside = out.at(20, 150);
  EXPECT_EQ(outside[0], 255);  // the background around it
}
