// Drawing surfaces inside the current GL context for a UI: a render target (a framebuffer object with a
// colour texture and a depth buffer) that a view is drawn into and a panel then shows, and a texture that
// holds an image (a footage frame). Both give the GL texture name a UI toolkit displays.
#pragma once

#include "render/gl_context.hpp"

namespace cohesim::render {

class RenderTarget {
 public:
  RenderTarget(int width, int height);  // throws RenderError when the framebuffer is incomplete
  ~RenderTarget();
  RenderTarget(const RenderTarget&) = delete;
  RenderTarget& operator=(const RenderTarget&) = delete;
  // Reallocates at a new size (nothing when the size is the same).
  void resize(int width, int height);
  // Draws go here until unbind() (back to the window's framebuffer).
  void bind() const;
  static void unbind();
  // Its pixels, top row first (GL keeps row 0 at the bottom: a UI shows the texture flipped, v from 1 to 0).
  Image read() const;
  unsigned texture() const { return colour_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void allocate();
  int width_, height_;
  unsigned framebuffer_ = 0, colour_ = 0, depth_ = 0;
};

class Texture {
 public:
  Texture();
  ~Texture();
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;
  void upload(const Image& image);  // rows top first: v = 0 is the image's top row
  unsigned id() const { return id_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  unsigned id_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace cohesim::render
