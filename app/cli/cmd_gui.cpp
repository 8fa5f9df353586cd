// `cohesim gui [CASE] [--footage CLIP]`: the desktop app (app/gui/desktop.hpp) in a GLFW window.
// `--frames N --screenshot FILE` runs N frames in a hidden window and saves the last; `--script FILE` runs a
// list of actions (app/gui/script.hpp) in a hidden window: both for tests under Xvfb and for benchmarks.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <filesystem>

#include "app/cli/commands.hpp"
#include "app/film/footage_calibration.hpp"
#include "app/gui/desktop.hpp"
#include "app/gui/script.hpp"
#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "render/gl_context.hpp"
#include "video/footage.hpp"

namespace fs = std::filesystem;

namespace cohesim::app {
namespace {

struct GuiOptions {
  std::string case_file, footage, screenshot, script;
  int frames = 0;
};

int gui_main(const GuiOptions& options) {
  GuiOptions o = options;
  // Without a case: the paper's 85 C case next to the sample experiment.
  if (o.case_file.empty() && o.footage.empty() &&
      fs::is_regular_file(std::string(COHESIM_ASSETS) + "/footage/synthetic-blob.mp4"))
    o.footage = std::string(COHESIM_ASSETS) + "/footage/synthetic-blob.mp4";
  if (!o.screenshot.empty() && o.frames <= 0) throw InputError("--screenshot needs --frames N");
  if (o.frames > 0 && !o.script.empty()) throw InputError("give --frames or --script, not both");
  std::vector<gui::ScriptAction> script;
  // The inputs are checked before a window opens.
  if (!o.script.empty()) script = gui::read_script(o.script);
  if (!o.case_file.empty()) load_case(o.case_file);
  if (!o.footage.empty()) {
    try {
      video::Footage clip(o.footage);
    } catch (const video::FootageError& e) {
      throw InputError(e.what());
    }
    if (sidecar_of(o.footage).empty())
      throw InputError("no calibration beside " + o.footage + " (" + o.footage +
                       ".calib.toml; see `cohesim measure --help`)");
  }
  const bool headless = o.frames > 0 || !o.script.empty();
  std::unique_ptr<render::GlContext> window;
  try {
    window = render::make_window_context(1600, 900, "cohesim", !headless);
  } catch (const render::RenderError& e) {
    throw InputError(e.what());
  }
  auto* handle = static_cast<GLFWwindow*>(window->native_handle());
  gui::Desktop desktop(*window, o.case_file, /*playing=*/o.script.empty());  // a script starts paused
  if (!o.footage.empty()) desktop.load_footage(o.footage);
  if (!o.script.empty()) {
    desktop.run_script(script, o.script);
    return 0;
  }
  for (int frame = 0; o.frames == 0 || frame < o.frames; ++frame) {
    if (o.frames == 0) {
      if (glfwWindowShouldClose(handle)) break;
      glfwWaitEventsTimeout(1.0 / 60.0);  // redraw at up to 60 Hz, leaving the cores to the runs
    } else {
      glfwPollEvents();
    }
    if (o.frames > 0 && frame == o.frames - 1 && !o.screenshot.empty()) desktop.screenshot(o.screenshot);
    desktop.frame();
    window->present();
  }
  return 0;
}

}  // namespace

Command add_gui_command(CLI::App& app) {
  auto* sub =
      app.add_subcommand("gui", "The desktop app: explore k live next to the footage (needs a display; Xvfb works)");
  auto o = std::make_shared<GuiOptions>();
  sub->add_option("case", o->case_file,
                  "Case file (default: the paper's 85 C case on the quick grid, next to the sample clip)");
  sub->add_option("--footage", o->footage,
                  "A clip of the experiment, its .calib.toml beside it, shown next to the runs");
  sub->add_option("--frames", o->frames, "Run this many UI frames in a hidden window, then exit (tests)");
  sub->add_option("--screenshot", o->screenshot, "With --frames: save the last frame as PNG");
  sub->add_option("--script", o->script,
                  "Run the actions of FILE in a hidden window (open, footage, k, step, screenshot, ...), then exit");
  return [o] { return gui_main(*o); };
}

}  // namespace cohesim::app
