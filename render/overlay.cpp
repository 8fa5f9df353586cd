#include "render/overlay.hpp"

#include <glad/gl.h>

#include <cmath>
#include <vector>

// stb_easy_font: a public-domain vector font as quads, from Debian's libstb-dev (a system header).
#include <stb/stb_easy_font.h>

namespace cohesim::render {
namespace {

const char* kVertex = R"(#version 330 core
layout(location = 0) in vec2 pixel;
layout(location = 1) in vec3 colour;
uniform vec2 size;
out vec3 v_colour;
void main() {
  v_colour = colour;
  gl_Position = vec4(2.0 * pixel.x / size.x - 1.0, 1.0 - 2.0 * pixel.y / size.y, 0.0, 1.0);
}
)";

const char* kFragment = R"(#version 330 core
in vec3 v_colour;
out vec4 frag;
void main() { frag = vec4(v_colour, 1.0); }
)";

constexpr float kFontUnits = 12.0f;  // stb_easy_font's line height in its units

}  // namespace

Overlay::Overlay() : program_(std::make_unique<GlProgram>(kVertex, kFragment)) {
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(2 * sizeof(float)));
  glBindVertexArray(0);
}

Overlay::~Overlay() {
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
}

void Overlay::rect(float x0, float y0, float x1, float y1, const Rgb c[4]) {
  const Vertex tl{x0, y0, c[0][0], c[0][1], c[0][2]}, tr{x1, y0, c[1][0], c[1][1], c[1][2]},
      br{x1, y1, c[2][0], c[2][1], c[2][2]}, bl{x0, y1, c[3][0], c[3][1], c[3][2]};
  triangles_.insert(triangles_.end(), {tl, tr, br, tl, br, bl});
}

void Overlay::rect(float x0, float y0, float x1, float y1, const Rgb& c) {
  const Rgb four[4] = {c, c, c, c};
  rect(x0, y0, x1, y1, four);
}

void Overlay::line(float x0, float y0, float x1, float y1, const Rgb& c, float width) {
  // A thin quad along the segment.
  const float dx = x1 - x0, dy = y1 - y0, len = std::hypot(dx, dy);
  if (len == 0.0f) return;
  const float nx = -dy / len * 0.5f * width, ny = dx / len * 0.5f * width;
  const Vertex a{x0 + nx, y0 + ny, c[0], c[1], c[2]}, b{x1 + nx, y1 + ny, c[0], c[1], c[2]},
      d{x1 - nx, y1 - ny, c[0], c[1], c[2]}, e{x0 - nx, y0 - ny, c[0], c[1], c[2]};
  triangles_.insert(triangles_.end(), {a, b, d, a, d, e});
}

void Overlay::triangle(float x0, float y0, float x1, float y1, float x2, float y2, const Rgb& c) {
  triangles_.insert(triangles_.end(), {Vertex{x0, y0, c[0], c[1], c[2]}, Vertex{x1, y1, c[0], c[1], c[2]},
                                       Vertex{x2, y2, c[0], c[1], c[2]}});
}

void Overlay::text(float x, float y, const std::string& s, float height, const Rgb& c) {
  std::vector<char> buffer(s.size() * 270 + 1000);  // stb_easy_font: up to ~270 bytes per character
  std::string copy = s;
  unsigned char colour[4] = {255, 255, 255, 255};
  const int quads = stb_easy_font_print(0, 0, copy.data(), colour, buffer.data(), int(buffer.size()));
  const float scale = height / kFontUnits;
  const float* v = reinterpret_cast<const float*>(buffer.data());  // x, y, z, rgba: 16 bytes a vertex
  for (int q = 0; q < quads; ++q) {
    const float* p = v + q * 16;
    auto at = [&](int k) { return Vertex{x + p[4 * k] * scale, y + p[4 * k + 1] * scale, c[0], c[1], c[2]}; };
    triangles_.insert(triangles_.end(), {at(0), at(1), at(2), at(0), at(2), at(3)});
  }
}

float Overlay::text_width(const std::string& s, float height) {
  std::string copy = s;
  return float(stb_easy_font_width(copy.data())) * height / kFontUnits;
}

void Overlay::flush(int width, int height) {
  if (triangles_.empty()) return;
  glDisable(GL_DEPTH_TEST);
  glUseProgram(program_->id());
  glUniform2f(program_->uniform("size"), float(width), float(height));
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(triangles_.size() * sizeof(Vertex)), triangles_.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(triangles_.size()));
  glBindVertexArray(0);
  glEnable(GL_DEPTH_TEST);
  triangles_.clear();
}

}  // namespace cohesim::render
