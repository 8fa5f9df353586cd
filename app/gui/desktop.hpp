// The desktop app (`cohesim gui`): the state a user explores and the panels that show it, in one window
// laid out as
//   Controls (left)  | Views: one to three runs side by side | Footage (the clip, synchronised by time)
//                    | Plots: front depth and velocity against time (runs, clip, Table 3) | Diagnose (once
//                    |   a diagnosis is shown or running: diagnose_panel.hpp)
// The runs compute on worker threads (live_run.hpp); every panel action is also a method, so a script
// (script.hpp) drives the same code a mouse does.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/film/velocity_table.hpp"
#include "app/gui/diagnose_panel.hpp"
#include "app/gui/footage_view.hpp"
#include "app/gui/live_run.hpp"
#include "app/gui/script.hpp"
#include "engine/case.hpp"
#include "render/gl_context.hpp"
#include "render/render_target.hpp"
#include "render/renderer.hpp"
#include "video/video_file.hpp"

namespace cohesim::app::gui {

struct Lesson;

class Desktop {
 public:
  static constexpr int kMaxRuns = 3;

  // With the window's context current. An empty case file: the paper's 85 C case on the quick grid.
  Desktop(render::GlContext& window, const std::string& case_file, bool playing);
  ~Desktop();
  Desktop(const Desktop&) = delete;
  Desktop& operator=(const Desktop&) = delete;

  // Builds and draws one UI frame into the window's back buffer (present() shows it).
  void frame();
  // Runs a script's actions (InputError "FILE:LINE: ..." when one fails); false after `quit`.
  bool run_script(const std::vector<ScriptAction>& actions, const std::string& name);

  // What the panels' controls do (InputError on bad input; the panels show it as the status line).
  void open_case(const std::string& path);
  void save_case(const std::string& path) const;
  void load_footage(const std::string& path);
  void set_runs(const std::vector<double>& k);
  void set_k(size_t run, double k);
  void set_key(const std::string& key, const std::string& value);
  // The paper's case at a temperature and resolution, in the physical model or as published (its runs: no
  // buoyancy, CFDEMcoupling's defaults: assets/cases/paper-*-as-published*.toml).
  void set_preset(int temperature_c, bool paper_resolution, bool as_published);
  void set_seed(int64_t seed);
  void set_view(const std::string& name);
  void set_colour(const std::string& name);
  void start_lesson(const Lesson& lesson);
  void play(bool on);
  void step(int intervals);  // waits for the runs
  void scrub(double t);
  void screenshot(const std::string& png);  // the next frame, as PNG + PNG.panels.json (the panels' places)
  void start_recording(const std::string& mp4);
  void stop_recording();
  void open_diagnosis(const std::string& diagnosis_json);
  // Diagnoses the current case (saved as OUT.case.toml) against the loaded footage into OUT, in the
  // background; `args` are cohesim diagnose's options (--k, --seeds, --effects, --cache, ...).
  void start_diagnosis(const std::string& out, const std::string& args);
  void wait_for_diagnosis();

 private:
  struct Slot {
    std::string note;                     // a lesson's label for the run, beside its k
    std::vector<CaseOverride> overrides;  // on the base case
    double k = 4000.0;
    std::unique_ptr<LiveRun> run;
    std::unique_ptr<render::RenderTarget> target;
    uint64_t drawn = ~uint64_t(0);  // the run version the target shows
  };
  struct Rect {
    float x, y, w, h;
  };

  Case case_of(const Slot& s) const;
  void restart(Slot& s);
  void restart_all();
  void rebase(const Case& c);
  void replace_runs(std::vector<Slot> next);  // new runs; the old ones kept when the new cannot start  // a new base
                                              // case for every run (the old one kept when the runs cannot start)
  const Particles& packing_for(const Case& c);
  void wait_for_runs();
  double shown_time() const;  // the clip's time: the first run's, or the scrubber's

  void controls_panel(const Rect& r);
  void views_panel(const Rect& r);
  void footage_panel(const Rect& r);
  void plots_panel(const Rect& r);
  void diagnose_panel(const Rect& r);
  void draw_view(Slot& s, int width, int height);
  void readouts(const Slot& s) const;
  void update_footage_image();
  void record_frame();
  void report(const std::exception& e);
  void write_screenshot(const std::string& png);

  render::GlContext& window_;
  render::Renderer renderer_;
  Case base_;
  std::string footage_path_, frame_path_ = "cohesim-frame.png", video_path_ = "cohesim-session.mp4", save_path_;
  std::vector<Slot> slots_;
  std::map<std::string, Particles> packings_;  // by the inputs of the packing
  bool playing_;
  int temperature_ = 85;
  bool paper_resolution_ = false, as_published_ = false;
  int view_ = 0, colour_ = 0, speed_ = 0;
  double field_mm_ = 120.0;  // height of the front and slice views' field (0: the whole tank)
  double azimuth_ = -60.0, elevation_ = 20.0;
  bool views_dirty_ = true;
  const Lesson* lesson_ = nullptr;
  std::string status_;
  bool status_error_ = false;

  std::unique_ptr<FootageView> footage_;
  DiagnosePanel diagnosis_;
  std::string diagnosis_path_ = "runs/diagnose/diagnosis.json", diagnosis_out_ = "runs/diagnose-gui",
              diagnosis_args_ = "--k 2000:8000:1000 --seeds 3";
  bool follow_ = true, overlay_ = true;
  double scrub_t_ = 0.0;
  std::unique_ptr<render::RenderTarget> clip_target_;  // the silhouette, at the clip's size
  render::Texture clip_texture_;
  std::string clip_key_;                             // what the texture shows
  std::vector<double> table_time_, table_velocity_;  // the paper's Table 3

  std::unique_ptr<video::VideoWriter> recording_;
  double next_record_time_ = 0.0;
  std::map<std::string, Rect> panels_;  // where each panel was drawn, for screenshots' .panels.json
  std::string pending_screenshot_, screenshot_error_;
};

}  // namespace cohesim::app::gui
