// The desktop app's Diagnose panel: a gap diagnosis (`cohesim diagnose`, app/diagnosis_report.hpp) of the
// case against the loaded footage, shown as
//   - the residual map: each observable's standardised residual before and after the leading candidate,
//     one coloured cell each (blue below the prediction, red above, white inside the noise), and for a clip
//     the image of where the silhouettes differ;
//   - the ranked effects: strength and interval, gap reduction, the criterion, whether it explains the gap;
//   - the before/after curves of each metric: measured, the prediction at k alone, with the leading effect.
// A diagnosis runs as a child `cohesim diagnose` process on a worker thread, so that the window keeps
// drawing; its runs go through the run cache, so a second diagnosis against the same case is quick. One
// made before is opened from its diagnosis.json.
#pragma once

#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "render/render_target.hpp"

namespace cohesim::app::gui {

class DiagnosePanel {
 public:
  DiagnosePanel() = default;
  ~DiagnosePanel();  // interrupts a running diagnosis (its finished runs stay in the cache)
  DiagnosePanel(const DiagnosePanel&) = delete;
  DiagnosePanel& operator=(const DiagnosePanel&) = delete;

  // Shows a diagnosis.json (InputError naming the file and what is wrong with it).
  void open(const std::string& diagnosis_json);
  // Starts `cohesim diagnose CASE --against AGAINST --out OUT ARGS` (InputError when one is running).
  void start(const std::string& case_file, const std::string& against, const std::string& out, const std::string& args);
  // Waits for a running diagnosis and opens its result (InputError when it failed, with its last line).
  void wait();
  bool running() const;
  bool empty() const { return d_.is_null() && !running(); }
  // One line: the verdict and the leading candidate, or the running diagnosis's last line.
  std::string summary() const;
  // The panel's contents, inside a window the caller has begun.
  void draw();

 private:
  void finish_if_done();

  nlohmann::json d_;
  std::string file_;
  render::Texture map_;
  bool has_map_ = false;

  mutable std::mutex mutex_;  // guards the fields below, shared with the worker
  std::thread worker_;
  bool busy_ = false, done_ = false;
  int exit_status_ = 0;
  int child_ = 0;  // the running diagnosis's pid (0: not known yet)
  std::string last_line_, result_;
};

}  // namespace cohesim::app::gui
