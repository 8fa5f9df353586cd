// The drawing code shared by the window and the off-screen backends: a scene seen through a camera,
// into the current context's framebuffer. Particles are sphere impostors (one camera-facing quad per
// particle, instanced; the fragment shader intersects the view ray with the sphere, shades it and writes
// its true depth), the tank is its twelve edges.
#pragma once

#include <memory>

#include "render/camera.hpp"
#include "render/colour_map.hpp"
#include "render/gl_context.hpp"
#include "render/gl_program.hpp"
#include "render/overlay.hpp"
#include "render/scene.hpp"

namespace cohesim::render {

struct Style {
  Rgb background{1.0f, 1.0f, 1.0f};
  Rgb particle{0.12f, 0.12f, 0.14f};  // colour mode "uniform"
  Rgb outline{0.35f, 0.35f, 0.35f};
  Rgb ink{0.05f, 0.05f, 0.05f};  // text, scale bar, arrows
  bool tank = true;
  bool annotations = true;  // caption, scale bar (orthographic views), colour legend
  int arrows_across = 15;   // velocity arrows along the slice's width (0: none)
  // The colour map's range for the slice's |u| or the particles' quantity: one for a whole video or montage
  // when hi > lo (values beyond it take the end colours); else each frame's own range.
  Range value_range{};
};

// The speeds of a slice's cells, |u| in m/s, x fastest.
std::vector<double> slice_speeds(const LiquidSlice& s);

// The colour of each particle for the scene's colour mode, and the range of the mapped quantity.
std::vector<Rgb> particle_colours(const Scene& scene, const Style& style, Range* range = nullptr);

class Renderer {
 public:
  Renderer();  // with a current GL 3.3 context
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Clears the framebuffer (the camera's size) and draws the scene.
  void draw(const Scene& scene, const Camera& camera, const Style& style = {});
  // A footage frame (or any image) on a textured quad over the pixels [x0, x1) × [y0, y1) of a
  // width × height framebuffer (origin top-left); `linear` filters it when scaled, else nearest.
  void draw_image(const Image& image, float x0, float y0, float x1, float y1, int width, int height,
                  bool linear = true);

 private:
  void draw_particles(const Scene& scene, const Camera& camera, const Style& style);
  void draw_lines(const std::vector<float>& xyz, const Camera& camera, const Rgb& colour);
  void draw_tank(const Scene& scene, const Camera& camera, const Style& style);
  void draw_slice(const LiquidSlice& slice, const Camera& camera, const Style& style);
  void draw_annotations(const Scene& scene, const Camera& camera, const Style& style);
  // A colour bar with its range, at the right edge.
  void legend(const Range& r, const std::string& label, const Camera& camera, const Style& style);

  std::unique_ptr<GlProgram> spheres_, lines_, textured_, screen_;
  std::unique_ptr<Overlay> overlay_;
  unsigned vao_ = 0, quad_ = 0, instances_ = 0, line_vao_ = 0, line_vbo_ = 0, tex_vao_ = 0, tex_vbo_ = 0, texture_ = 0,
           image_texture_ = 0;
};

}  // namespace cohesim::render
