// Where the drawing goes: one small interface, two backends. The drawing code (renderer.hpp) is the same
// for both; each backend loads the GL entry points through its own lookup (glad), so one binary can hold
// both without a libGL dispatcher in the way (shared/STACK.md).
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace cohesim::render {

// An RGB image, rows top to bottom, 3 bytes a pixel.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
  const uint8_t* at(int x, int y) const { return &rgb[(size_t(y) * size_t(width) + size_t(x)) * 3]; }
};

class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual int width() const = 0;
  virtual int height() const = 0;
  virtual void make_current() = 0;
  // The window system's handle (GLFWwindow* for a window; null off screen), for a UI toolkit's backend.
  virtual void* native_handle() const { return nullptr; }
  // Shows the frame drawn (a window's buffer swap); nothing off screen.
  virtual void present() {}
  // The finished frame (after drawing, before any swap), top row first. By default glReadPixels.
  virtual Image read_frame() const;
};

// Off-screen rendering with OSMesa (llvmpipe): no display needed. Throws RenderError when the size is
// zero or beyond what the implementation supports, or when a 3.3 core context cannot be made.
std::unique_ptr<GlContext> make_offscreen_context(int width, int height);

// A desktop window (GLFW) with a GL 3.3 core context; needs a display (DISPLAY, or Xvfb). Throws
// RenderError when there is none or the context cannot be made.
std::unique_ptr<GlContext> make_window_context(int width, int height, const std::string& title, bool visible = true);

struct RenderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace cohesim::render
