// An off-screen 1920×1080 frame of the paper's scene: 6000 particles (a 10 mm blob spreading into a ring,
// random) over the liquid slice of 60 × 200 cells, in the front view, with caption, scale bar and legend.
// Prints ms per frame drawn (glFinish included) and per frame read back, mean over all but the first
// (shader compilation) of FRAMES.  Usage: bench_render_frame [FRAMES=20] [WIDTH=1920] [HEIGHT=1080]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"

using namespace cohesim;
using namespace cohesim::render;

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 20, w = argc > 2 ? std::atoi(argv[2]) : 1920,
            h = argc > 3 ? std::atoi(argv[3]) : 1080;
  auto ctx = make_offscreen_context(w, h);
  Renderer renderer;
  Scene scene;
  scene.box = {0.06, 0.06, 0.2};
  scene.colour = ColourMode::speed;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 6000; ++i) {
    const double a = 2 * M_PI * (i % 360) / 360.0, r = 0.008 + 0.002 * n(rng);
    scene.particles.position.push_back({0.03 + r * std::cos(a), 0.03 + r * std::sin(a), 0.12 + 0.003 * n(rng)});
    scene.particles.radius.push_back(265e-6);
    scene.particles.velocity.push_back({0.0, 0.0, -0.04 + 0.01 * n(rng)});
  }
  LiquidSlice s;
  s.origin = {0, 0.03, 0}, s.dx = s.dz = 1e-3, s.nx = 60, s.nz = 200;
  for (int k = 0; k < s.nz; ++k)
    for (int i = 0; i < s.nx; ++i) {
      const double x = (i + 0.5) * 1e-3 - 0.03, z = (k + 0.5) * 1e-3 - 0.12;
      s.velocity.push_back({0.0, 0.0, -0.1 * std::exp(-(x * x + z * z) / (2 * 0.008 * 0.008))});
    }
  scene.slice = s;
  const Camera cam = front_camera(scene.box, w, h);
  using Clock = std::chrono::steady_clock;
  double draw = 0, read = 0;
  for (int f = 0; f < frames; ++f) {
    const auto t0 = Clock::now();
    renderer.draw(scene, cam);
    const auto t1 = Clock::now();
    const Image img = ctx->read_frame();
    const auto t2 = Clock::now();
    if (f > 0)
      draw += std::chrono::duration<double, std::milli>(t1 - t0).count(),
          read += std::chrono::duration<double, std::milli>(t2 - t1).count();
    if (img.rgb.empty()) return 1;
  }
  const int timed = std::max(1, frames - 1);
  std::printf("render %dx%d, 6000 particles + 60x200 slice: %.1f ms per frame drawn, %.1f ms read back (%d frames)\n",
              w, h, draw / timed, read / timed, timed);
}
