// The image route against the particles: a blob rendered through a camera set from a footage calibration
// and measured with the footage's metrics gives the front and width the particle positions give exactly;
// filmed through the lens blur its calibration states, it reads as a clip that lens blurred.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "app/film/filmed_run.hpp"
#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include "video/blob_metrics.hpp"
#include "video/optics.hpp"

using namespace cohesim;

namespace {

// A blob of 1500 paper particles (0.53 mm), uniform in an ellipsoid of semi-axes `semi` about the point 50 mm
// under the surface of a 60 × 60 × 200 mm tank.
render::Scene ellipsoid_blob(std::mt19937_64& rng, const Vec3& semi) {
  render::Scene scene;
  scene.box = {0.06, 0.06, 0.2};
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  while (scene.particles.size() < 1500) {
    const Vec3 d{u(rng), u(rng), u(rng)};
    if (dot(d, d) > 1.0) continue;
    scene.particles.position.push_back(Vec3{0.03, 0.03, 0.15} + Vec3{d.x * semi.x, d.y * semi.y, d.z * semi.z});
    scene.particles.radius.push_back(2.65e-4);
  }
  return scene;
}

}  // namespace

TEST(ImageRoute, RenderedBlobMeasuresAsItsParticles) {
  const int w = 480, h = 1100;
  const double px = 2e-4, surface = 60;  // 0.2 mm a pixel, the surface 60 rows down
  auto ctx = render::make_offscreen_context(w, h);
  render::Renderer renderer;
  std::mt19937_64 rng(11);
  for (double spread : {1.0, 2.5}) {  // a compact blob and a spread-out one
    const render::Scene scene = ellipsoid_blob(rng, {0.006 * spread, 0.006 * spread, 0.005});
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
  std::mt19937_64 rng(3);
  const render::Scene scene = ellipsoid_blob(rng, {0.006, 0.003, 0.005});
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

TEST(ImageRoute, ARunFilmedThroughTheLensBlurReadsAsTheClipThatLensBlurred) {
  // A synthetic clip is a sharp frame blurred by its lens (video/optics.hpp); a run set against it is filmed
  // through the blur its calibration states (blur_px). At 0.4 mm a pixel a paper particle is 1.3 px across
  // and a blurred lone one fades under the threshold: read sharp, the same blob measures otherwise.
  const int w = 240, h = 400;
  std::mt19937_64 rng(23);
  const render::Scene scene = ellipsoid_blob(rng, {0.012, 0.012, 0.006});
  app::FootageCalibration sharp;
  sharp.scale.m_per_px = 4e-4, sharp.scale.surface_row = 20;
  app::FootageCalibration lens_blurred = sharp;
  lens_blurred.blur_px = 1.0;
  auto ctx = render::make_offscreen_context(w, h);
  render::Renderer renderer;

  app::FilmedRun plain(*ctx, renderer, sharp, scene.box);
  render::Image clip = plain.film(scene);
  const video::BlobMeasurement read_sharp = plain.measure(clip);
  video::OpticalModel lens;  // the synthetic camera's lens alone
  lens.gradient = 0, lens.vignette = 0, lens.noise = 0, lens.blur_px = 1.0;
  video::apply_optics(clip.rgb, w, h, lens, 0);
  const video::BlobMeasurement from_clip = plain.measure(clip);
  ASSERT_TRUE(from_clip.found);

  app::FilmedRun through(*ctx, renderer, lens_blurred, scene.box);
  const video::BlobMeasurement filmed = through.measure(through.film(scene));
  ASSERT_TRUE(filmed.found);
  EXPECT_EQ(filmed.front_depth_m, from_clip.front_depth_m);
  EXPECT_EQ(filmed.width_m, from_clip.width_m);
  EXPECT_EQ(filmed.area_m2, from_clip.area_m2);
  std::printf("blob area read sharp %.2f mm^2, through the blur %.2f mm^2\n", read_sharp.area_m2 * 1e6,
              from_clip.area_m2 * 1e6);
  EXPECT_GT(std::abs(read_sharp.area_m2 - from_clip.area_m2), 0.01 * from_clip.area_m2);
}
