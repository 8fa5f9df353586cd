// `cohesim gui [CASE]`: the desktop app (GLFW + Dear ImGui over the shared renderer). This first version:
// the case's blob falling live (front, top, 3d or slice view), the simulation on a worker thread, a k slider
// that restarts the run from the same packing, the paper's temperature presets, play/pause and readouts; `--frames N --screenshot FILE` runs N UI
// frames and saves the window (for tests under Xvfb).
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include "app/commands.hpp"
#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/metrics.hpp"
#include "engine/simulation.hpp"
#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include "render/snapshot.hpp"
#include "video/image_io.hpp"

namespace cohesim::app {
namespace {

struct GuiOptions {
  std::string case_file, screenshot;
  int frames = 0;
};

// The simulation on its own thread: advances in coupling intervals while playing and publishes a
// snapshot every 0.005 s of simulated time (the quick case computes at about 1/100 of real time here).
class LiveRun {
 public:
  LiveRun(Case c, const Particles& start) : case_(std::move(c)), sim_(case_, start), scene_(render::snapshot_of(sim_)) {
    worker_ = std::thread([this] { loop(); });
  }
  ~LiveRun() {
    stop_ = true;
    worker_.join();
  }
  render::Scene scene() {
    std::lock_guard<std::mutex> lock(mutex_);
    return scene_;
  }
  MetricsRow metrics() {
    std::lock_guard<std::mutex> lock(mutex_);
    return metrics_;
  }
  std::atomic<bool> playing{true};

 private:
  void loop() {
    const int64_t chunk = std::max<int64_t>(1, std::llround(0.005 / case_.time.dem_dt / sim_.coupling_interval())) * sim_.coupling_interval();
    while (!stop_) {
      if (!playing || sim_.time() >= case_.run.duration) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        continue;
      }
      sim_.advance(chunk);
      render::Scene s = render::snapshot_of(sim_);
      const MetricsRow m = measure_metrics(sim_.dem(), sim_.time(), nullptr, sim_.coupling());
      std::lock_guard<std::mutex> lock(mutex_);
      scene_ = std::move(s), metrics_ = m;
    }
  }
  Case case_;
  Simulation sim_;
  std::mutex mutex_;
  render::Scene scene_;
  MetricsRow metrics_;
  std::atomic<bool> stop_{false};
  std::thread worker_;
};

int gui(const GuiOptions& o) {
  Case c = o.case_file.empty() ? Case{} : load_case(o.case_file);
  Particles start = initial_particles(c);
  int view = 0, temperature = 2;
  std::unique_ptr<render::GlContext> window;
  try {
    window = render::make_window_context(1600, 900, "cohesim", o.frames == 0);
  } catch (const render::RenderError& e) {
    throw InputError(e.what());
  }
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui_ImplGlfw_InitForOpenGL(static_cast<GLFWwindow*>(window->native_handle()), true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  render::Renderer renderer;
  auto run = std::make_unique<LiveRun>(c, start);
  float k = float(c.cohesion.k);
  for (int frame = 0; o.frames == 0 || frame < o.frames; ++frame) {
    if (o.frames == 0 && glfwWindowShouldClose(static_cast<GLFWwindow*>(window->native_handle()))) break;
    glfwPollEvents();
    render::Scene scene = run->scene();
    scene.caption = c.name;
    const int w = window->width(), h = window->height();
    static const char* kViews[] = {"front", "top", "3d", "slice"};
    if (view != 3) scene.slice.reset();  // the liquid only in the slice view
    const render::Camera cam = view == 1   ? render::top_camera(scene.box, w, h)
                               : view == 2 ? render::orbit_camera(scene.box, -60.0, 20.0, 0.45, w, h)
                                           : render::front_camera(scene.box, w, h);
    renderer.draw(scene, cam);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(float(w) - 360, 20), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(340, 220), ImGuiCond_Always);
    ImGui::Begin("Controls");
    bool restart = ImGui::SliderFloat("k (J/m^3)", &k, 0.0f, 12000.0f, "%.0f");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("cohesion energy density k of SJKR2, F = k A (J/m^3)");
    ImGui::Combo("view", &view, kViews, 4);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("front: x-z projection; top: x-y; 3d: orbit; slice: liquid speed (m/s) on the central x-z plane");
    // Temperature presets (Table 1), on the quick grid: particle size and density, liquid density and viscosity.
    static const char* kTemperatures[] = {"75 C", "80 C", "85 C"};
    if (ImGui::Combo("temperature", &temperature, kTemperatures, 3)) {
      const char* files[] = {"paper-75C-quick.toml", "paper-80C-quick.toml", "paper-85C-quick.toml"};
      const std::string path = std::string(COHESIM_ASSETS) + "/cases/" + files[temperature];
      Case preset = load_case(path);
      preset.cohesion.k = k;
      c = preset;
      start = initial_particles(c);
      restart = true;
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("the paper's Table 1: swollen particle diameter and density, dodecane density and viscosity (quick grid)");
    bool playing = run->playing;
    if (ImGui::Button(playing ? "Pause" : "Play")) run->playing = !playing;
    ImGui::SameLine();
    if (ImGui::Button("Reset")) restart = true;
    const MetricsRow m = run->metrics();  // the run's own metrics (metrics.csv's definitions)
    ImGui::Text("t = %.3f s", scene.time);
    ImGui::Text("u_p = %.4f m/s", -m.centroid_vz);
    ImGui::Text("%zu particles", scene.particles.size());
    ImGui::End();
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (restart) {
      run.reset();
      c.cohesion.k = k;
      run = std::make_unique<LiveRun>(c, start);
    }
    if (o.frames > 0 && frame == o.frames - 1 && !o.screenshot.empty()) {
      const render::Image img = window->read_frame();
      video::write_png(o.screenshot, img.width, img.height, img.rgb.data());
    }
    window->present();
  }
  run.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  return 0;
}

}  // namespace

Command add_gui_command(CLI::App& app) {
  auto* sub = app.add_subcommand("gui", "The desktop app: the blob falling live, k on a slider (needs a display)");
  auto o = std::make_shared<GuiOptions>();
  sub->add_option("case", o->case_file, "Case file (default: the paper's 85 C case)");
  sub->add_option("--frames", o->frames, "Run this many UI frames in a hidden window, then exit (tests)");
  sub->add_option("--screenshot", o->screenshot, "With --frames: save the last frame as PNG");
  return [o] { return gui(*o); };
}

}  // namespace cohesim::app
