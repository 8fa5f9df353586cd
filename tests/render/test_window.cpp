// The window backend (GLFW, here under Xvfb) and the off-screen one (OSMesa) in the same process draw the
// same scene to the same pixels: a frame exported on a server is the frame a user sees on screen.
#include <gtest/gtest.h>

#include <cstdlib>

#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"

using namespace cohesim;
using namespace cohesim::render;

namespace {

Scene blob() {
  Scene s;
  s.colour = ColourMode::height;
  for (int i = 0; i < 400; ++i) {
    const double a = 0.1 * i;
    s.particles.position.push_back({0.03 + 0.006 * std::cos(a), 0.03 + 0.006 * std::sin(a), 0.1 + 0.00005 * i});
    s.particles.radius.push_back(4e-4);
  }
  s.caption = "window vs off screen";
  return s;
}

Image draw(GlContext& ctx, const Scene& scene, const Camera& cam) {
  ctx.make_current();
  Renderer r;
  r.draw(scene, cam);
  return ctx.read_frame();
}

}  // namespace

TEST(Window, SameFrameOnScreenAndOffScreen) {
  ASSERT_NE(std::getenv("DISPLAY"), nullptr) << "run under xvfb-run";
  const int w = 320, h = 240;
  auto window = make_window_context(w, h, "cohesim test", false);
  auto offscreen = make_offscreen_context(w, h);
  const Scene scene = blob();
  for (const Camera& cam : {front_camera(scene.box, w, h), orbit_camera(scene.box, 30, 20, 0.3, w, h)}) {
    const Image a = draw(*window, scene, cam), b = draw(*offscreen, scene, cam);
    ASSERT_EQ(a.rgb.size(), b.rgb.size());
    size_t differ = 0, drawn = 0;
    for (size_t i = 0; i < a.rgb.size(); i += 3) {
      differ += std::abs(a.rgb[i] - b.rgb[i]) + std::abs(a.rgb[i + 1] - b.rgb[i + 1]) +
                    std::abs(a.rgb[i + 2] - b.rgb[i + 2]) >
                6;
      drawn += a.rgb[i] < 250;
    }
    EXPECT_GT(drawn, 1000u);                 // the blob and the text are there
    EXPECT_LE(differ, a.rgb.size() / 3000);  // and agree pixel for pixel (all but 0.1%)
  }
}
