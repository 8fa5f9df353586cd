#include "render/gl_context.hpp"

#include <glad/gl.h>

#include <algorithm>

namespace cohesim::render {

Image GlContext::read_frame() const {
  Image img;
  img.width = width(), img.height = height();
  std::vector<uint8_t> rows(size_t(img.width) * size_t(img.height) * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, img.width, img.height, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  // GL's row 0 is the bottom row.
  img.rgb.resize(rows.size());
  const size_t stride = size_t(img.width) * 3;
  for (int y = 0; y < img.height; ++y)
    std::copy_n(&rows[size_t(img.height - 1 - y) * stride], stride, &img.rgb[size_t(y) * stride]);
  return img;
}

}  // namespace cohesim::render
