// The OSMesa backend: a GL 3.3 core context drawing into a buffer in memory.
#include <glad/gl.h>  // first: it stands in for GL/gl.h, which osmesa.h would include

#include <GL/osmesa.h>

#include <string>

#include "render/gl_context.hpp"

namespace cohesim::render {
namespace {

GLADapiproc lookup(const char* name) { return reinterpret_cast<GLADapiproc>(OSMesaGetProcAddress(name)); }

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext(int w, int h) : w_(w), h_(h) {
    if (w <= 0 || h <= 0) throw RenderError("image size " + std::to_string(w) + "x" + std::to_string(h) + " is empty");
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!ctx_) throw RenderError("OSMesa could not create an OpenGL 3.3 core context");
    int max_w = 0, max_h = 0;
    OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_w);
    OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_h);
    if ((max_w > 0 && w > max_w) || (max_h > 0 && h > max_h)) {
      OSMesaDestroyContext(ctx_);
      throw RenderError("image size " + std::to_string(w) + "x" + std::to_string(h) + " exceeds OSMesa's limit of " +
                        std::to_string(max_w) + "x" + std::to_string(max_h));
    }
    buffer_.resize(size_t(w) * size_t(h) * 4);
    make_current();
  }
  ~OsMesaContext() override { OSMesaDestroyContext(ctx_); }
  int width() const override { return w_; }
  int height() const override { return h_; }
  // The drawing lands in our own buffer (RGBA, bottom row first): read it there, after the GL finishes.
  Image read_frame() const override {
    glFinish();
    Image img;
    img.width = w_, img.height = h_;
    img.rgb.resize(size_t(w_) * size_t(h_) * 3);
    for (int y = 0; y < h_; ++y) {
      const unsigned char* src = &buffer_[size_t(h_ - 1 - y) * size_t(w_) * 4];
      uint8_t* dst = &img.rgb[size_t(y) * size_t(w_) * 3];
      for (int x = 0; x < w_; ++x)
        dst[3 * x] = src[4 * x], dst[3 * x + 1] = src[4 * x + 1], dst[3 * x + 2] = src[4 * x + 2];
    }
    return img;
  }
  void make_current() override {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, w_, h_))
      throw RenderError("OSMesa could not make its context current");
    // Another backend may have loaded its own entry points since (glad's are process-wide).
    if (!gladLoadGL(lookup)) throw RenderError("could not load the OpenGL functions through OSMesa");
  }

 private:
  int w_, h_;
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> make_offscreen_context(int width, int height) {
  return std::make_unique<OsMesaContext>(width, height);
}

}  // namespace cohesim::render
