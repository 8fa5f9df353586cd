// The GLFW backend: a desktop window with a GL 3.3 core context (forward compatible). The GL entry points
// are loaded through glfwGetProcAddress whenever the window's context is made current, so an OSMesa
// context in the same process (which loads its own) keeps working.
#include <glad/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <string>

#include "render/gl_context.hpp"

namespace cohesim::render {
namespace {

class GlfwWindow final : public GlContext {
 public:
  GlfwWindow(int w, int h, const std::string& title, bool visible) {
    if (w <= 0 || h <= 0) throw RenderError("window size " + std::to_string(w) + "x" + std::to_string(h) + " is empty");
    if (!glfwInit()) throw RenderError("GLFW could not start (no display? set DISPLAY or use `cohesim render`)");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
    window_ = glfwCreateWindow(w, h, title.c_str(), nullptr, nullptr);
    if (!window_) {
      glfwTerminate();
      throw RenderError("GLFW could not open a " + std::to_string(w) + "x" + std::to_string(h) +
                        " window with an OpenGL 3.3 core context");
    }
    make_current();
  }
  ~GlfwWindow() override {
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  int width() const override {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return w;
  }
  int height() const override {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return h;
  }
  void make_current() override {
    glfwMakeContextCurrent(window_);
    if (!gladLoadGL(glfwGetProcAddress)) throw RenderError("could not load the OpenGL functions through GLFW");
  }
  void* native_handle() const override { return window_; }
  void present() override { glfwSwapBuffers(window_); }

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace

std::unique_ptr<GlContext> make_window_context(int width, int height, const std::string& title, bool visible) {
  return std::make_unique<GlfwWindow>(width, height, title, visible);
}

}  // namespace cohesim::render
