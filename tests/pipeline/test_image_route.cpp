// The image route against the particles: a blob rendered through a camera set from a footage calibration
// and measured with the footage's metrics gives the front and width the particle positions give exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include "video/blob_metrics.hpp"

using namespace cohesim;

TEST(ImageRoute, RenderedBlobMeasuresAsItsParticles) {
  const int w = 480, h = 1100;
  const double px = 2e-4, surface = 60;  // 0.2 mm a pixel, the surface 60 rows down
  auto ctx = render::make_offscreen_context(w, h);
  render::Renderer renderer;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double spread : {1.0, 2.5}) {  // a compact blob and a spread-out one
    render::Scene scene;
    scene.box = {0.06, 0.06, 0.2};
    while (scene.particles.size() < 1500) {
      const Vec3 d{u(rng), u(rng), u(rng)};
      if (dot(d, d) > 1.0) continue;
      scene.particles.position.push_back(Vec3{0.03, 0.03, 0.15} + Vec3{d.x * 0.006 * spread, d.y * 0.006 * spread, d.z * 0.005});
      scene.particles.radius.push_back(2.65e-4);
    }
    render::Style style;  // white backlight, dark particles: the shadowgraph look
    style.tank = false, style.annotations = false;
    renderer.draw(scene, render::calibrated_front_camera(scene.box, w, h, px, surface), style);
    const render::Image img = ctx->read_frame();
    video::ImageScale s;
    s.m_per_px = px, s.surface_row = surface;
    s.open_px = 0, s.min_fragment_px = 2;  // a noise-free frame: keep lone particles (2.6 px across here)
    const video::BlobMeasurement m = video::measure_blob(img.rgb.data(), img.width, img.height, s);
    ASSERT_TRUE(m.found);
    double lowest = 1e9, left = 1e9, right = -1e9;
    const auto& p = scene.particles;
    for (size_t i = 0; i < p.size(); ++i)
      lowest = std::min(lowest, p.position[i].z - p.radius[i]), left = std::min(left, p.position[i].x - p.radius[i]),
      right = std::max(right, p.position[i].x + p.radius[i]);
    EXPECT_NEAR(m.front_depth_m, scene.box.z - lowest, px) << "spread " << spread;  // within 1 px
    EXPECT_NEAR(m.width_m, right - left, 0.02 * (right - left)) << "spread " << spread;
    EXPECT_EQ(m.polarity, video::Polarity::dark_on_bright);
  }
}

TEST(ImageRoute, PerspectiveCameraMeasuresOnItsMidPlane) {
  // A pinhole 0.5 m in front of the tank's mid-plane, f = 2500 px: 0.2 mm a pixel there. A blob ±3 mm about
  // the mid-plane measures as its particles to within the perspective's own spread (0.6% of the depth).
  const int w = 480, h = 1100;
  const double distance = 0.5, focal = 2500, px = distance / focal, surface = 60;
  auto ctx = render::make_offscreen_context(w, h);
  render::Renderer renderer;
  render::Scene scene;
  scene.box = {0.06, 0.06, 0.2};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  while (scene.particles.size() < 1500) {
    const Vec3 d{u(rng), u(rng), u(rng)};
    if (dot(d, d) > 1.0) continue;
    scene.particles.position.push_back(Vec3{0.03, 0.03, 0.15} + Vec3{d.x * 0.006, d.y * 0.003, d.z * 0.005});
    scene.particles.radius.push_back(2.65e-4);
  }
  const render::Camera cam = render::calibrated_perspective_camera(scene.box, w, h, distance, focal, surface);
  // The surface line of the mid-plane lands on its row; the tank's centre line on the middle column.
  EXPECT_NEAR(cam.project({0.03, 0.03, 0.2}).y(), surface, 1e-6);
  EXPECT_NEAR(cam.project({0.03, 0.03, 0.1}).x(), 0.5 * w, 1e-6);
  render::Style style;
  style.tank = false, style.annotations = false;
  renderer.draw(scene, cam, style);
  const render::Image img = ctx->read_frame();
  video::ImageScale s;
  s.m_per_px = px, s.surface_row = surface, s.open_px = 0, s.min_fragment_px = 2;
  const video::BlobMeasurement m = video::measure_blob(img.rgb.data(), img.width, img.height, s);
  double lowest = 1e9, left = 1e9, right = -1e9;
  const auto& p = scene.particles;
  for (size_t i = 0; i < p.size(); ++i)
    lowest = std::min(lowest, p.position[i].z - p.radius[i]), left = std::min(left, p.position[i].x - p.radius[i]),
    right = std::max(right, p.position[i].x + p.radius[i]);
  const double depth = scene.box.z - lowest;
  EXPECT_NEAR(m.front_depth_m, depth, px + 0.006 * depth);
  EXPECT_NEAR(m.width_m, right - left, 0.03 * (right - left));
}
