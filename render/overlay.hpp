// 2D drawing over a frame, in pixel coordinates (origin top-left, y down): filled rectangles with a colour
// per corner (colour bars), lines, and text (stb_easy_font's vector font, ASCII). Primitives are batched
// and drawn by flush().
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/colour_map.hpp"
#include "render/gl_program.hpp"

namespace cohesim::render {

class Overlay {
 public:
  Overlay();
  ~Overlay();
  Overlay(const Overlay&) = delete;
  Overlay& operator=(const Overlay&) = delete;

  // Corners clockwise from the top-left: colours c[0] top-left, c[1] top-right, c[2] bottom-right,
  // c[3] bottom-left.
  void rect(float x0, float y0, float x1, float y1, const Rgb c[4]);
  void rect(float x0, float y0, float x1, float y1, const Rgb& c);
  void line(float x0, float y0, float x1, float y1, const Rgb& c, float width = 1.0f);
  void triangle(float x0, float y0, float x1, float y1, float x2, float y2, const Rgb& c);
  // Text with its top-left corner at (x, y); `height` in pixels (the font's capitals are 7 units tall).
  void text(float x, float y, const std::string& s, float height, const Rgb& c);
  static float text_width(const std::string& s, float height);
  // Draws everything batched since the last flush onto a width × height framebuffer.
  void flush(int width, int height);

 private:
  struct Vertex {
    float x, y, r, g, b;
  };
  std::vector<Vertex> triangles_;
  std::unique_ptr<GlProgram> program_;
  unsigned vao_ = 0, vbo_ = 0;
};

}  // namespace cohesim::render
