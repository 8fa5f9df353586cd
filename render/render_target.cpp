#include "render/render_target.hpp"

#include <glad/gl.h>

#include <algorithm>
#include <string>

namespace cohesim::render {

RenderTarget::RenderTarget(int width, int height) : width_(width), height_(height) { allocate(); }

RenderTarget::~RenderTarget() {
  glDeleteFramebuffers(1, &framebuffer_);
  glDeleteTextures(1, &colour_);
  glDeleteRenderbuffers(1, &depth_);
}

void RenderTarget::allocate() {
  if (width_ < 1 || height_ < 1)
    throw RenderError("render target of " + std::to_string(width_) + "x" + std::to_string(height_) + " pixels");
  if (!framebuffer_) glGenFramebuffers(1, &framebuffer_), glGenTextures(1, &colour_), glGenRenderbuffers(1, &depth_);
  glBindTexture(GL_TEXTURE_2D, colour_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, width_, height_, 0, GL_RGB, GL_UNSIGNED_BYTE, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width_, height_);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour_, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE) throw RenderError("the framebuffer of a render target is incomplete");
}

void RenderTarget::resize(int width, int height) {
  if (width == width_ && height == height_) return;
  width_ = width, height_ = height;
  allocate();
}

void RenderTarget::bind() const { glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_); }

void RenderTarget::unbind() { glBindFramebuffer(GL_FRAMEBUFFER, 0); }

Image RenderTarget::read() const {
  bind();
  Image img;
  img.width = width_, img.height = height_;
  std::vector<uint8_t> rows(size_t(width_) * size_t(height_) * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  unbind();
  img.rgb.resize(rows.size());
  const size_t stride = size_t(width_) * 3;
  for (int y = 0; y < height_; ++y)
    std::copy_n(&rows[size_t(height_ - 1 - y) * stride], stride, &img.rgb[size_t(y) * stride]);
  return img;
}

Texture::Texture() { glGenTextures(1, &id_); }

Texture::~Texture() { glDeleteTextures(1, &id_); }

void Texture::upload(const Image& image) {
  glBindTexture(GL_TEXTURE_2D, id_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image.width, image.height, 0, GL_RGB, GL_UNSIGNED_BYTE, image.rgb.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  width_ = image.width, height_ = image.height;
}

}  // namespace cohesim::render
